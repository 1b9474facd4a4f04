"""A dispersion's path into a scenario (``nodes.plant.vehicle.damping_ratio``,
``faults.sensor.attitude_bias_rad[2]``): split, read, written (no ROS imports; below the spec
and the cases that both use it)."""
from __future__ import annotations

import re

_INDEX = re.compile(r"^(.*)\[(\d+)\]$")


def split_path(p: str) -> tuple[tuple[str, ...], int | None]:
    """``("nodes", node, a, b, c)`` and the element index of ``...c[i]`` (None)."""
    m = _INDEX.match(p)
    base, idx = (m[1], int(m[2])) if m else (p, None)
    return tuple(base.split(".")), idx


def get_in(d: dict, keys: tuple, idx: int | None = None):
    node = d
    for k in keys:
        node = node[k]
    return node if idx is None else node[idx]


def set_in(d: dict, keys: tuple, value, idx: int | None = None) -> None:
    node = d
    for k in keys[:-1]:
        node = node.setdefault(k, {})
    if idx is None:
        node[keys[-1]] = value
    else:
        node[keys[-1]][idx] = value
