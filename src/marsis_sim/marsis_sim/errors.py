"""The error a user's input gets (one line naming the field and its allowed range), in a
module of its own: the CLI's start catches it without loading numpy."""


class ParameterError(ValueError):
    """A parameter is missing, malformed or out of its allowed range."""
