"""The integrated vehicle: hybrid-coordinate model, full assembly, modes, state space, dynamics."""
