"""Pre-flight checks of a scenario, before any process starts (no ROS imports).

One rule, one place: unknown keys (with the closest known key, the file and the line), and
for each node the overrides against the node's own parameter files, which define every
parameter it reads with its default (a key they do not have is unknown; a value of another
type than the file's is wrong), then the same validators the nodes apply to the merged
parameters (the plant's loop, spacecraft, vehicle and orbit; the disturbance profile).
"""
from __future__ import annotations

from pathlib import Path

from ..keycheck import LazyLines, check_keys
from ..params import ParameterError, deep_update, merged_parameters


def _kind(v) -> str:
    if isinstance(v, bool):
        return "true or false"
    if isinstance(v, (int, float)):
        return "a number"
    if isinstance(v, str):
        return "a string"
    if isinstance(v, list):
        return "a list"
    if isinstance(v, dict):
        return "a mapping"
    return type(v).__name__


def _walk_overrides(path: Path, ov, schema: dict, prefix: tuple, lines: dict) -> None:
    if not isinstance(ov, dict):
        raise ParameterError(f"{path}:{lines.get(prefix, '?')}: '{'.'.join(prefix)}' must be a mapping, "
                             f"got {ov!r}")
    check_keys(path, ov, list(schema), prefix)
    for k, v in ov.items():
        key, want = (*prefix, k), schema[k]
        if isinstance(want, dict):
            _walk_overrides(path, v, want, key, lines)
        elif _kind(v) != _kind(want) and not (isinstance(want, list) and isinstance(v, list)):
            raise ParameterError(f"{path}:{lines.get(key, '?')}: '{'.'.join(key)}' = {v!r}: allowed "
                                 f"{_kind(want)} (as the node's parameter files have it)")


def check_node(path: Path, name: str, files: list[Path], overrides: dict, run: dict) -> dict:
    """The overrides of node ``name`` against its parameter files, then its own validators on
    the merged parameters (with the ``run`` parameters the launcher adds); returns those."""
    schema = merged_parameters(files, name)
    if overrides and files:
        _walk_overrides(path, overrides, schema, ("nodes", name, "overrides"), LazyLines(path))
    merged = deep_update(deep_update(schema, overrides or {}), run)
    try:
        if name in ("plant", "disturbance"):
            from ..physics.epoch import epoch_ns
            epoch_ns(merged.get("epoch_utc"))
        if name == "plant":
            from ..loop_params import LoopParams
            from ..physics.orbit import OrbitParams
            LoopParams.from_dict(merged)
            OrbitParams.from_dict(merged)
            if (merged.get("plant") or {}).get("model", "flexible") == "rigid":
                from ..physics.spacecraft import SpacecraftParams
                SpacecraftParams.from_dict(merged)
            else:
                from ..physics.vehicle.model import VehicleParams
                VehicleParams.from_dict(merged)
        elif name == "disturbance":
            from ..physics.disturbance import TorqueProfile
            TorqueProfile.from_dict(merged)
        elif name == "scene":
            from ..visual.scene import SceneParams
            SceneParams.from_dict(merged)
        elif name == "sensors":                  # every model built as the node builds it
            from ..sensors.suite import SensorSuite
            SensorSuite.from_node_parameters(merged)
    except ParameterError as exc:
        raise ParameterError(f"{path}: node '{name}': {exc}") from None
    except (KeyError, TypeError, ValueError) as exc:
        raise ParameterError(f"{path}: node '{name}': parameters not valid ({exc.__class__.__name__}: {exc})") from None
    return merged
