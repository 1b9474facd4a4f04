"""Parameter access for the flight software: clear errors naming the field and its range.

The flight software reads the same ROS params files as the simulator (``ros_ws/config``),
through ROS parameters in the node or :func:`load_params_file` in tests and harnesses; it
never imports the truth model.
"""
from __future__ import annotations

from pathlib import Path
from typing import Mapping

import numpy as np
import yaml


class ConfigError(ValueError):
    """A flight-software parameter is missing, malformed or out of range."""


def load_params_file(path: str | Path, node_name: str = "adcs") -> dict:
    """``/**`` and ``node_name`` sections of a ROS params file, merged (node wins)."""
    try:
        data = yaml.safe_load(Path(path).read_text())
    except (OSError, yaml.YAMLError) as exc:
        raise ConfigError(f"cannot load parameter file {path}: {exc}") from exc
    out: dict = {}
    for key in ("/**", node_name):
        sec = (data or {}).get(key) or {}
        for k, v in (sec.get("ros__parameters") or {}).items():
            if isinstance(v, dict) and isinstance(out.get(k), dict):
                out[k] = {**out[k], **v}
            else:
                out[k] = v
    return out


def load_params_files(paths, node_name: str = "adcs") -> dict:
    """Several params files merged in order (later files win per top-level section), as
    ``--params-file`` given in that order does for the node."""
    out: dict = {}
    for path in paths:
        for k, v in load_params_file(path, node_name).items():
            out[k] = {**out.get(k, {}), **v} if isinstance(v, dict) else v
    return out


def from_ros_parameters(flat: Mapping[str, object]) -> dict:
    """ROS parameters (dotted names, as a node declares them from a params file) as the
    nested dict the params file spells, which the ``from_dict`` readers take."""
    out: dict = {}
    for name, value in flat.items():
        *parents, leaf = name.split(".")
        node = out
        for part in parents:
            node = node.setdefault(part, {})
        node[leaf] = value
    return out


def _get(p: Mapping, field: str):
    node = p
    for part in field.split("."):
        if not isinstance(node, Mapping) or part not in node:
            raise ConfigError(f"missing parameter '{field}'")
        node = node[part]
    return node


def number(p: Mapping, field: str, lo: float, hi: float) -> float:
    v = _get(p, field)
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not np.isfinite(v):
        raise ConfigError(f"parameter '{field}' must be a finite number, got {v!r}")
    if not lo <= v <= hi:
        raise ConfigError(f"parameter '{field}' = {v} is outside the allowed range [{lo}, {hi}]")
    return float(v)


def vector(p: Mapping, field: str, length: int | None = None) -> np.ndarray:
    v = _get(p, field)
    try:
        a = np.asarray(v, dtype=float).ravel()
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"parameter '{field}' must be a list of numbers, got {v!r}") from exc
    if (length is not None and a.size != length) or not np.all(np.isfinite(a)):
        raise ConfigError(f"parameter '{field}' must be {length or 'some'} finite numbers, got {v!r}")
    return a
