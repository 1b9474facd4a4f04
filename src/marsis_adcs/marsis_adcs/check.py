"""The flight software's own check of its parameters, before a run (no ROS): everything the
node builds from them at its start, and its timeline against the run's length. The
simulator's scenario check calls it by name (``marsis_adcs.check:check_parameters``), as
a ground segment runs the on-board software's validator on a command load; it never imports
this package otherwise."""
from __future__ import annotations

from typing import Mapping

from .config import ConfigError, number


def check_parameters(p: Mapping, duration_s: float | None = None) -> None:
    """ConfigError, naming the parameter, for anything the node would refuse at its start."""
    from .modes import timeline
    from .software import AttitudeSoftware
    dt = number(p, "step_s", 1e-4, 10.0)
    nav = (p.get("navigation") or {}).get("sensors", "ideal")
    if nav not in ("ideal", "flown"):
        raise ConfigError(f"parameter 'navigation.sensors' = {nav!r}: allowed ideal, flown")
    AttitudeSoftware(p, dt, sun_sensors=nav == "flown")
    if nav == "flown":
        from .navigation import NavigationParams
        NavigationParams.from_dict(p)
    if p.get("timeline") and "modes" not in p:
        raise ConfigError("parameter 'timeline': telecommands need the modes (modes.yaml among the adcs node's "
                          "parameter files)")
    timeline(p, duration_s)
