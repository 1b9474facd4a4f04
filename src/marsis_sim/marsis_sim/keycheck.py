"""Unknown keys, said well (the parameter layer; no ROS imports): every reader of a versioned
YAML file (scenarios, campaign specs, requirements, the mass budget) refuses a key it does not
know with one line naming it, the closest known key, the file and the line. Every room may use
these; they import nothing of the project but its error type."""
from __future__ import annotations

from pathlib import Path

import yaml

from .errors import ParameterError


def key_lines(path: Path) -> dict[tuple, int]:
    """1-based line of every mapping key in a YAML file, by its key path."""
    out: dict[tuple, int] = {}

    def walk(node, prefix):
        if isinstance(node, yaml.MappingNode):
            for k, v in node.value:
                key = prefix + (k.value,)
                out[key] = k.start_mark.line + 1
                walk(v, key)
    try:
        walk(yaml.compose(path.read_text()), ())
    except yaml.YAMLError:
        pass
    return out


class LazyLines:
    """:func:`key_lines` of a file, read only when a message asks for a line (a check that
    passes, the usual case, never parses the file for its lines)."""

    def __init__(self, path: Path):
        self.path, self._lines = path, None

    def get(self, key: tuple, default=None):
        if self._lines is None:
            self._lines = key_lines(self.path)
        return self._lines.get(key, default)


def closest(word, choices) -> str:
    """``did you mean 'x'? `` for the closest of ``choices`` to ``word``, or ''."""
    import difflib
    close = difflib.get_close_matches(str(word), [str(c) for c in choices], n=1, cutoff=0.5)
    return f"did you mean '{close[0]}'? " if close else ""


def check_keys(path: Path, mapping: dict, allowed, prefix: tuple = ()) -> None:
    """An unknown key is an error naming it, the closest known key, the file and the line."""
    import difflib
    lines = None
    for k in mapping:
        if k not in allowed:
            lines = lines or key_lines(path)
            close = difflib.get_close_matches(str(k), allowed, n=1, cutoff=0.5)
            where = ".".join((*prefix, str(k)))
            hint = f"did you mean '{'.'.join((*prefix, close[0]))}'? " if close else ""
            known = ", ".join(list(allowed)[:15]) + (", ..." if len(allowed) > 15 else "")
            raise ParameterError(f"{path}:{lines.get((*prefix, k), '?')}: unknown key '{where}': {hint}"
                                 f"known: {known}")
