"""Reading and validating the versioned YAML parameter files of ``ros_ws/config``.

The files use the ROS 2 ``--params-file`` layout (``<node>: {ros__parameters: {...}}``, with
``/**`` for values every node receives), so that the nodes and the pure libraries read the
very same file. Every read goes through :func:`require` / :func:`require_vector`, which name
the missing or bad field and its allowed range.
"""
from __future__ import annotations

import copy
import functools
import os
from pathlib import Path
from typing import Any, Mapping

import numpy as np
import yaml


from .errors import ParameterError
from .yamlio import Loader, load as parse_yaml     # noqa: F401 (the parameter files' reader)


def load_yaml(path: str | Path, what: str = "parameter file") -> dict:
    """Parse a YAML file into a dict, with a clear error for a missing, empty or malformed
    file (``what`` names the kind of file in that error: "scenario file", ...). Files are
    parsed once per content (a scenario's parameter files are read by several checks)."""
    path = Path(path)
    try:
        st = os.stat(path)
        key = (str(path), st.st_ino, st.st_size, st.st_mtime_ns, st.st_ctime_ns)
        data = _BY_STAT.get(key)
        if data is None:
            data = _parse(str(path), path.read_text(), what)
            if len(_BY_STAT) > 256:
                _BY_STAT.clear()
            _BY_STAT[key] = data
    except OSError as exc:
        raise ParameterError(f"cannot read {what} {path}: {exc.strerror}") from exc
    return _copy(data)


#: parsed files by their identity on disk (inode, size, modification and change times): a file
#: read again unchanged is not read again (a campaign's cases check the same files many times)
_BY_STAT: dict = {}


def _copy(v):
    """A copy of parsed YAML (mappings, lists, scalars), as ``copy.deepcopy`` makes it, at a
    fifth of its cost (a scenario's check reads a file many times)."""
    if isinstance(v, dict):
        return {k: _copy(x) for k, x in v.items()}
    if isinstance(v, list):
        return [_copy(x) for x in v]
    return copy.deepcopy(v) if not isinstance(v, (str, int, float, bool, type(None))) else v


@functools.lru_cache(maxsize=256)
def _parse(path: str, text: str, what: str) -> dict:
    try:
        data = parse_yaml(text)
    except yaml.YAMLError as exc:            # one line: where and what, not the YAML excerpt
        mark = getattr(exc, "problem_mark", None)
        where = f", line {mark.line + 1} column {mark.column + 1}" if mark is not None else ""
        problem = getattr(exc, "problem", None) or exc.__class__.__name__
        raise ParameterError(f"malformed YAML in {path}{where}: {problem}") from exc
    if data is None:
        raise ParameterError(f"{path}: the {what} is empty (a mapping of keys was expected)")
    if not isinstance(data, dict):
        raise ParameterError(f"{path}: top level must be a mapping of keys, got {_kind(data)}")
    return data


def _kind(v) -> str:
    return {list: "a list", str: "a string", int: "a number", float: "a number", bool: "true or false"}.get(
        type(v), type(v).__name__)


def node_parameters(path: str | Path, node_name: str) -> dict:
    """The ``ros__parameters`` a node named ``node_name`` gets from a params file.

    ``/**`` entries apply to every node and are overridden by the node's own section.
    """
    data = load_yaml(path)
    merged: dict = {}
    for key in ("/**", node_name, "/" + node_name):
        section = data.get(key)
        if section is None:
            continue
        if not isinstance(section, dict) or "ros__parameters" not in section:
            raise ParameterError(f"{path}: section '{key}' must hold 'ros__parameters'")
        deep_update(merged, section["ros__parameters"] or {})
    return merged


def merged_parameters(files, node_name: str, config: Path | None = None, overrides: Mapping | None = None) -> dict:
    """The parameters ``node_name`` gets from several params files (later files win), as
    ``--params-file`` given in that order does, plus optional nested ``overrides``."""
    out: dict = {}
    for f in files:
        deep_update(out, node_parameters((config or config_dir()) / f, node_name))
    return deep_update(out, overrides or {})


#: The plant's parameter files of each vehicle parameter set (see README, "Parameter sets").
PARAMETER_SETS = {
    # the default: the bus of the mass budget, no frequency used to build it
    "predictive": ("timing.yaml", "spacecraft.yaml", "orbit.yaml", "plant.yaml",
                   "booms_calibrated.yaml", "vehicle.yaml"),
    # the same, the bus's pitch inertia fitted to the paper's 0.0835 Hz bus oscillation (needs a bus
    # no budget allows): the set the paper's scenarios run
    "calibrated": ("timing.yaml", "spacecraft.yaml", "orbit.yaml", "plant.yaml",
                   "booms_calibrated.yaml", "vehicle_calibrated.yaml"),
    # fitted to the paper's Table 2 on purpose: not physical
    "paper_replica": ("timing.yaml", "spacecraft.yaml", "orbit.yaml", "plant.yaml",
                      "booms_paper_replica.yaml", "vehicle_paper_replica.yaml"),
}
DEFAULT_SET = "predictive"


def plant_parameters(set_name: str = DEFAULT_SET, config: Path | None = None, **overrides) -> dict:
    """The plant's parameters under a parameter set, with nested ``overrides`` per section
    (e.g. ``vehicle={"damping_ratio": 0.05}``)."""
    if set_name not in PARAMETER_SETS:
        raise ParameterError(f"parameter set {set_name!r}: allowed {tuple(PARAMETER_SETS)}")
    return merged_parameters(PARAMETER_SETS[set_name], "plant", config, overrides)


def deep_update(base: dict, extra: Mapping) -> dict:
    """Recursively merge ``extra`` into ``base`` (in place) and return ``base``."""
    for k, v in extra.items():
        if isinstance(v, Mapping) and isinstance(base.get(k), dict):
            deep_update(base[k], v)
        else:
            base[k] = v
    return base


def nest(flat: Mapping[str, Any]) -> dict:
    """Turn ROS dotted parameter names (``a.b.c``) back into nested dicts."""
    out: dict = {}
    for name, value in flat.items():
        node = out
        *parents, leaf = name.split(".")
        for p in parents:
            node = node.setdefault(p, {})
        node[leaf] = value
    return out


def _lookup(params: Mapping, field: str):
    node: Any = params
    for part in field.split("."):
        if not isinstance(node, Mapping) or part not in node:
            raise ParameterError(f"missing parameter '{field}'")
        node = node[part]
    return node


def check_number(value, name: str, lo: float, hi: float, kind: type = float):
    """``value`` as ``kind`` when it is a number (an integer for ``int``) in ``[lo, hi]``;
    else ParameterError ``{name} = {value!r}: allowed a number in [lo, hi]`` (for the keys of
    files that are not ROS parameter files: requirements, faults)."""
    number = isinstance(value, (int, float)) and not isinstance(value, bool)
    if not number or (kind is int and not float(value).is_integer()) or not (lo <= value <= hi):
        raise ParameterError(f"{name} = {value!r}: allowed {'an integer' if kind is int else 'a number'} "
                             f"in [{lo:g}, {hi:g}]")
    return kind(value)


def require(params: Mapping, field: str, lo: float | None = None, hi: float | None = None,
            kind: type = float, default: Any = ...) -> Any:
    """Read ``field`` (dotted path) as ``kind``; check ``lo <= value <= hi`` for numbers."""
    try:
        value = _lookup(params, field)
    except ParameterError:
        if default is not ...:
            return default
        raise
    if kind is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ParameterError(f"parameter '{field}' must be a number, got {value!r}")
        value = float(value)
        if not np.isfinite(value):
            raise ParameterError(f"parameter '{field}' must be finite, got {value}")
    elif kind is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ParameterError(f"parameter '{field}' must be an integer, got {value!r}")
    elif kind is bool:
        if not isinstance(value, bool):
            raise ParameterError(f"parameter '{field}' must be true or false, got {value!r}")
    elif kind is str:
        if not isinstance(value, str):
            raise ParameterError(f"parameter '{field}' must be a string, got {value!r}")
    if kind in (float, int):
        if (lo is not None and value < lo) or (hi is not None and value > hi):
            raise ParameterError(
                f"parameter '{field}' = {value} is outside the allowed range "
                f"[{'-inf' if lo is None else lo}, {'inf' if hi is None else hi}]")
    return value


def require_vector(params: Mapping, field: str, length: int | None = None,
                   lo: float | None = None, hi: float | None = None,
                   default: Any = ...) -> np.ndarray:
    """Read ``field`` as a finite float array (optionally of a given length and range)."""
    try:
        value = _lookup(params, field)
    except ParameterError:
        if default is not ...:
            return np.asarray(default, dtype=float)
        raise
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ParameterError(f"parameter '{field}' must be a list of numbers, got {value!r}") from exc
    if length is not None and arr.size != length:
        raise ParameterError(f"parameter '{field}' must have {length} values, got {arr.size}")
    if not np.all(np.isfinite(arr)):
        raise ParameterError(f"parameter '{field}' must be finite, got {value!r}")
    if (lo is not None and np.any(arr < lo)) or (hi is not None and np.any(arr > hi)):
        raise ParameterError(
            f"parameter '{field}' = {value} has values outside the allowed range "
            f"[{'-inf' if lo is None else lo}, {'inf' if hi is None else hi}]")
    return arr


def config_dir() -> Path:
    """``ros_ws/config`` of this repository (``MARSIS_CONFIG_DIR`` overrides it; else
    ``MARSIS_ROOT``'s; else the workspace this module lies in, from ``src/`` or from
    ``ros_ws/install``)."""
    import os
    env = os.environ.get("MARSIS_CONFIG_DIR")
    if env:
        return Path(env)
    root = os.environ.get("MARSIS_ROOT")
    if root:
        return Path(root) / "ros_ws" / "config"
    return _tree_config_dir()


@functools.lru_cache(maxsize=1)
def _tree_config_dir() -> Path:
    """``ros_ws/config`` of the workspace this module lies in (looked for once)."""
    here = Path(__file__).resolve()
    for up in here.parents:
        if (up / "ros_ws" / "config").is_dir():
            return up / "ros_ws" / "config"
    return here.parents[3] / "ros_ws" / "config"
