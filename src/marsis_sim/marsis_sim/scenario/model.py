"""A scenario file, checked whole before any process starts (no ROS imports).

:data:`SCENARIO_SCHEMA` is the one list of the keys a scenario may hold, each with its
meaning and default: the pre-flight check accepts exactly these, and the reference
documentation is generated from it.
"""
from __future__ import annotations

import os
import re
import shutil
import sys
from dataclasses import dataclass, field
from pathlib import Path

from ..nodes import NODE_CLASSES
from ..params import ParameterError, config_dir, load_yaml, require
from ..keycheck import check_keys, key_lines
from .check import check_node

#: the ROS_DOMAIN_IDs a scenario may name: the range ROS 2 recommends on Linux (Fast DDS ports)
DOMAIN_IDS = (0, 101)

MODULES = {**{name: module for name, (module, _cls) in NODE_CLASSES.items()},
           "adcs": "marsis_adcs.adcs_node"}

#: every key of a scenario file: (meaning, default)
SCENARIO_SCHEMA = {
    "name": ("run name, a plain file name: the bag is `out_dir/<name>` (then `_2`, `_3`, ...)", "required"),
    "duration_s": ("simulated time [s], a whole number of steps, up to 1e7", "required"),
    "step_s": ("control period and plant step [s], 1e-4..10", "required"),
    "mode": ("`lockstep` (the plant is the clock) or `realtime` (wall-clock timer)", "`lockstep`"),
    "out_dir": ("bag directory, relative to the repository root (`marsis launch --out` overrides it)", "`bags`"),
    "params_dir": ("parameter files, relative to the scenario; a file not there is taken from the "
                   "workspace's `ros_ws/config`", "`../config`"),
    "nodes": ("per node: `params` (files, in order), `overrides` (nested parameters, win over the "
              "files), `command` (executable for a node not shipped, e.g. your controller: it is run)",
              "must include `plant`"),
    "required_inputs": ("inputs the lock-step plant waits for each step: `command`, `disturbance`",
                        "those whose node runs"),
    "domain_id": ("ROS_DOMAIN_ID, 0..101; one held by another run is an error", "a free one in 1..100"),
    "wall_timeout_s": ("the launcher stops a run that takes longer [s], 1..1e6", "3600"),
    "faults": ("fault injection between the flight software and the plant (sensor noise and bias, "
               "command delay, drop, corruption, a wheel failure)", "none"),
    "epoch_utc": ("mission epoch, ISO 8601 UTC: ROS time (stamps, `/clock`, bag log times) = epoch + "
                  "simulation time", "`timing.yaml`'s"),
    "layout": ("`processes`: every node its own process; `composed`: the simulator's nodes in one "
               "process, the flight software and user nodes in their own", "`processes`"),
    "node_start": ("how the shipped nodes' processes start: `fork`, from one process that has imported "
                   "their common libraries once (numpy, rclpy, the interfaces: a run starts sooner, on two "
                   "cores each interpreter's imports were most of the start); `exec`, each its own interpreter "
                   "(`python -m <module>`)", "`fork`"),
    "sensors": ("what the flight software measures its attitude with: `ideal`, the plant's true attitude "
                "and rates (the paper's perfect sensors); `flown`, the sensors of `sensors.yaml` as the "
                "`sensors` node models them (gyros, star trackers), the software estimating its attitude on "
                "board (its datasheet is that node's parameters)", "`ideal`"),
    "telecommands": ("the flight software's on-board timeline: a list of `{at_s: T, command: ...}` in time "
                     "order within the run (set_mode, slew, unload, fdir: docs/reference/flight-software.md); the "
                     "`adcs` node needs modes.yaml", "none"),
}
SCENARIO_KEYS = tuple(SCENARIO_SCHEMA)
#: the flight software's own check of its parameters, called by name before a run (it is not
#: imported otherwise: the simulator and the flight software meet through topics and files)
FSW_CHECK = "marsis_adcs.check:check_parameters"
SENSOR_MODES = ("ideal", "flown")
LAYOUTS = ("processes", "composed")
NODE_STARTS = ("fork", "exec")
NODE_KEYS = ("params", "overrides", "command")
#: a run name names a directory: no separators, no parent, no control characters
_PLAIN_NAME = re.compile(r"[^/\\\x00-\x1f\x7f]+")


def default_command(name: str) -> list[str]:
    """How the launcher runs a shipped node: its module, with this Python."""
    return [sys.executable, "-m", MODULES[name]]


def check_run_name(name, where) -> str:
    """``name`` if it is a plain file name; else ParameterError naming ``where`` (a string, or
    a function that makes it, called only for the message)."""
    if not isinstance(name, str) or not _PLAIN_NAME.fullmatch(name) or name in (".", ".."):
        where = where() if callable(where) else where
        raise ParameterError(f"{where} = {name!r}: allowed a plain file name (no '/', '\\', no '.' or '..', "
                             f"no control characters): the bag's directory is named after it")
    return name


@dataclass
class NodeSpec:
    name: str
    command: list[str]                   # executable and its arguments, before --ros-args
    params: list[Path]
    overrides: dict = field(default_factory=dict)


@dataclass
class Scenario:
    name: str
    duration_s: float
    step_s: float
    mode: str
    out_dir: Path
    nodes: dict[str, NodeSpec]
    wall_timeout_s: float
    domain_id: int | None
    required_inputs: list[str] | None = None   # None: command if an adcs/controller node runs
    faults: dict | None = None                 # the fault injection (sil/faults.py)
    epoch_utc: str | None = None               # None: the parameter files' (timing.yaml)
    layout: str = "processes"                  # or composed: the simulator's nodes in one process
    node_start: str = "fork"                   # or exec: each shipped node its own interpreter
    merged: dict = field(default_factory=dict)  # node -> the parameters it gets (checked)
    sensors: str = "ideal"                     # or flown: the sensors node, on-board estimation
    telecommands: list = field(default_factory=list)   # the flight software's timeline (as written)

    @classmethod
    def load(cls, path: str | Path, out_dir: str | Path | None = None) -> "Scenario":
        path = Path(path).resolve()
        return cls.from_dict(load_yaml(path, "scenario file"), path, out_dir)

    @classmethod
    def from_dict(cls, d: dict, path: str | Path, out_dir: str | Path | None = None) -> "Scenario":
        """A scenario's mapping, checked as :meth:`load` checks a file (``path``: where it is
        said to come from, for the messages and the relative paths)."""
        path = Path(path).resolve()
        check_keys(path, d, SCENARIO_KEYS)
        base = path.parent
        for key in ("params_dir", "out_dir", "name"):
            if key in d and not isinstance(d[key], str):
                raise ParameterError(f"{path}: '{key}' = {d[key]!r}: allowed a string (a path)"
                                     if key != "name" else f"{path}: 'name' = {d[key]!r}: allowed a string")
        if "name" in d:
            check_run_name(d["name"], lambda: f"{path}:{key_lines(path).get(('name',), '?')}: 'name'")
        pdir = (base / d.get("params_dir", "../config")).resolve()
        nodes_d = d.get("nodes")
        if not isinstance(nodes_d, dict) or "plant" not in nodes_d:
            found = f" (it has: {', '.join(map(str, nodes_d))})" if isinstance(nodes_d, dict) else ""
            raise ParameterError(f"{path}: 'nodes' must be a mapping that includes 'plant'{found}")
        nodes = {name: _node(path, pdir, name, nd) for name, nd in nodes_d.items()}
        mode = require(d, "mode", kind=str, default="lockstep")
        if mode not in ("lockstep", "realtime"):
            raise ParameterError(f"{path}: 'mode' = {mode!r}: allowed lockstep, realtime")
        root = Path(os.environ.get("MARSIS_ROOT") or Path.cwd())
        out = Path(out_dir) if out_dir else root / d.get("out_dir", "bags")
        dom = d.get("domain_id")
        req = d.get("required_inputs")
        if req is not None and (not isinstance(req, list) or
                                any(r not in ("command", "disturbance") for r in req)):
            raise ParameterError(f"{path}: 'required_inputs' must be a list of 'command', "
                                 f"'disturbance'; got {req!r}")
        duration, step = require(d, "duration_s", 0.0, 1e7), require(d, "step_s", 1e-4, 10.0)
        n_steps = round(duration / step)
        if duration <= 0 or abs(n_steps * step - duration) > 1e-9 * max(duration, 1.0):
            raise ParameterError(f"{path}: 'duration_s' = {duration} must be a positive whole number of "
                                 f"steps of step_s = {step} (e.g. {max(n_steps, 1) * step:g})")
        epoch = d.get("epoch_utc")
        if epoch is not None:
            from ..physics.epoch import epoch_ns
            try:
                epoch_ns(epoch)
            except ParameterError as exc:
                raise ParameterError(f"{path}: {exc}") from None
        merged = {}
        for name, spec in nodes.items():
            run = {"step_s": step, "duration_s": duration, "loop": {"mode": mode}} if name == "plant" \
                else {"step_s": step}
            if epoch is not None:
                run["epoch_utc"] = epoch
            merged[name] = check_node(path, name, spec.params, spec.overrides, run)
        faults = d.get("faults")
        if faults is not None:
            _check_faults(path, faults, merged["plant"])
        _check_fsw_model(path, merged)
        layout = d.get("layout", "processes")
        if layout not in LAYOUTS:
            raise ParameterError(f"{path}: 'layout' = {layout!r}: allowed {', '.join(LAYOUTS)}")
        start = d.get("node_start", "fork")
        if start not in NODE_STARTS:
            raise ParameterError(f"{path}: 'node_start' = {start!r}: allowed {', '.join(NODE_STARTS)}")
        sensors = d.get("sensors", "ideal")
        if sensors not in SENSOR_MODES:
            raise ParameterError(f"{path}: 'sensors' = {sensors!r}: allowed {', '.join(SENSOR_MODES)}")
        if (sensors == "flown") != ("sensors" in nodes):
            raise ParameterError(f"{path}: 'sensors: flown' and a 'sensors' node go together (the node models "
                                 f"the sensors: nodes.sensors.params [timing.yaml, orbit.yaml, sensors.yaml]); "
                                 f"here sensors is {sensors!r} and the nodes are {', '.join(nodes)}")
        if sensors == "flown" and "adcs" not in nodes:
            raise ParameterError(f"{path}: 'sensors: flown' needs the flight software ('adcs' node) to read them")
        if "adcs" in nodes and "controller" in nodes and \
                (merged.get("adcs", {}).get("navigation") or {}).get("commands", True):
            raise ParameterError(f"{path}: nodes 'adcs' and 'controller' would both command the wheels: beside a "
                                 f"controller the flight software runs as the navigation alone (sensors: flown, "
                                 f"nodes.adcs.overrides.navigation.commands: false)")
        if "adcs" in nodes and (merged.get("adcs", {}).get("navigation") or {}).get("commands", True) is False:
            if sensors != "flown":
                raise ParameterError(f"{path}: 'nodes.adcs.overrides.navigation.commands: false' (the navigation alone) "
                                     f"needs 'sensors: flown': with the ideal sensors there is nothing to estimate")
            if "controller" not in nodes:
                raise ParameterError(f"{path}: the flight software runs as the navigation alone "
                                     f"(navigation.commands: false) and no 'controller' node commands the wheels")
        if sensors == "flown" and (faults or {}).get("sensor"):
            raise ParameterError(f"{path}: 'faults.sensor' turns the ideal sensors' truth; with 'sensors: flown' the "
                                 f"sensors node's own figures are the sensor errors (nodes.sensors.overrides)")
        tcs = d.get("telecommands") or []
        if not isinstance(tcs, list):
            raise ParameterError(f"{path}: 'telecommands' = {tcs!r}: allowed a list of "
                                 f"{{at_s: T, command: ...}} in time order")
        if tcs and "adcs" not in nodes:
            raise ParameterError(f"{path}: 'telecommands' go to the flight software: the scenario has no 'adcs' node")
        sc = cls(require(d, "name", kind=str), duration,
                 step, mode, out.resolve(), nodes,
                 require(d, "wall_timeout_s", 1.0, 1e6, default=3600.0),
                 None if dom is None else int(require(d, "domain_id", *DOMAIN_IDS, kind=int)), req,
                 faults or None, epoch, layout, start, merged, sensors, list(tcs))
        if "adcs" in nodes and nodes["adcs"].command == default_command("adcs"):
            _check_flight_software(path, sc)
        return sc

    def epoch_ns(self) -> int:
        """The mission epoch the plant stamps its steps from [ns since 1970]."""
        from ..physics.epoch import epoch_ns
        return epoch_ns(self.merged.get("plant", {}).get("epoch_utc"))

    def disturbance_span_s(self) -> tuple[float, float] | None:
        """When the disturbance node's profile acts, in seconds from the run's start (None: no
        disturbance node, or a profile that never acts)."""
        if "disturbance" not in self.merged:
            return None
        from ..physics.disturbance import TorqueProfile
        span = TorqueProfile.from_dict(self.merged["disturbance"]).span_s()
        if span is None:
            return None
        t0 = float((self.merged.get("plant", {}).get("plant") or {}).get("t_start_s", 0.0))
        return span[0] - t0, span[1] - t0


def _node(path: Path, pdir: Path, name, nd) -> NodeSpec:
    nd = nd or {}
    if not isinstance(nd, dict):
        raise ParameterError(f"{path}: node '{name}' must be a mapping of {', '.join(NODE_KEYS)}")
    check_keys(path, nd, NODE_KEYS, ("nodes", str(name)))
    for key, want in (("params", list), ("command", list), ("overrides", dict)):
        if key in nd and not isinstance(nd[key], want):
            raise ParameterError(f"{path}: 'nodes.{name}.{key}' = {nd[key]!r}: allowed "
                                 f"{'a list' if want is list else 'a mapping'}")
    if "params" in nd and not all(isinstance(f, str) for f in nd["params"]):
        raise ParameterError(f"{path}: 'nodes.{name}.params' = {nd['params']!r}: allowed a list of file names")
    if "command" in nd:
        cmd = [str(c) for c in nd["command"]]
        if not cmd or not (shutil.which(cmd[0]) or (Path(cmd[0]).is_file() and os.access(cmd[0], os.X_OK))):
            raise ParameterError(f"{path}: 'nodes.{name}.command': executable "
                                 f"{cmd[0] if cmd else ''!r} not found (on PATH or as an executable file)")
    elif name in MODULES:
        cmd = default_command(name)
    else:
        raise ParameterError(f"{path}: node '{name}' needs a 'command' (known nodes: {sorted(MODULES)})")
    files = []
    for f in nd.get("params", []):
        # the scenario's own params_dir first, then the workspace's ros_ws/config, so that a
        # scenario copied elsewhere still finds the shipped files
        tried = [pdir / f, config_dir() / f]
        fp = next((c.resolve() for c in tried if c.is_file()), None)
        if fp is None:
            tried = [c.resolve() for c in tried]
            raise ParameterError(f"{path}: node '{name}': parameter file {f!r} not found in "
                                 f"{tried[0].parent} or {tried[1].parent}")
        load_yaml(fp)   # malformed YAML is reported now, not by a node later
        files.append(fp)
    return NodeSpec(name, cmd, files, nd.get("overrides") or {})


#: ``spacecraft.model_set`` of a flight software whose inertia is stated on purpose (a knowledge error)
ASSUMED_MODEL = "assumed"


def _check_flight_software(path: Path, sc: "Scenario") -> None:
    """The shipped flight software's parameters as its node will get them (the files, the
    overrides and what the launcher adds), checked by its own validator (:data:`FSW_CHECK`):
    a bad one is one line naming the key before any process starts. A timeline's key
    ``timeline.tc_003`` is the scenario's ``telecommands[3]``."""
    import importlib
    import re
    from .derived import flight_software_parameters
    mod, fn = FSW_CHECK.split(":")
    try:
        check = getattr(importlib.import_module(mod), fn)
    except ImportError:                     # (a tree without the flight software: nothing to check)
        return
    try:
        check(flight_software_parameters(sc), sc.duration_s)
    except ValueError as exc:
        msg = re.sub(r"timeline\.tc_(\d+)", lambda m: f"telecommands[{int(m.group(1))}]", str(exc))
        raise ParameterError(f"{path}: node 'adcs': {msg}") from None


def _check_fsw_model(path: Path, merged: dict) -> None:
    """The flight software's vehicle model (``spacecraft.model_set`` of an ``adcs_inertia_*``
    file) is of the set the flexible plant runs: its feed-forward assumes that inertia. An
    inertia that differs on purpose says so: ``model_set: assumed`` beside it."""
    plant, adcs = merged.get("plant") or {}, merged.get("adcs") or {}
    if (plant.get("plant") or {}).get("model", "flexible") == "rigid" or not adcs:
        return
    model = (adcs.get("spacecraft") or {}).get("model_set")
    ran = (plant.get("vehicle") or {}).get("set")
    if model == ASSUMED_MODEL or ran is None:
        return
    if model is None:
        raise ParameterError(f"{path}: node 'adcs': its spacecraft.inertia_kgm2 is spacecraft.yaml's rigid bus, not "
                             f"the flexible {ran!r} vehicle the plant runs: give the adcs node adcs_inertia_{ran}.yaml "
                             f"after spacecraft.yaml (or, for a knowledge error on purpose, override "
                             f"spacecraft.inertia_kgm2 and set spacecraft.model_set: {ASSUMED_MODEL})")
    if model != ran:
        raise ParameterError(f"{path}: node 'adcs': spacecraft.model_set = {model!r} (its adcs_inertia_*.yaml) but "
                             f"the plant runs the {ran!r} vehicle: give the adcs node adcs_inertia_{ran}.yaml")


def _check_faults(path: Path, faults, plant_params: dict) -> None:
    from ..physics.spacecraft import WheelParams
    from ..physics.wheel_failure import WheelFailure
    from ..sil.faults import FaultPlan
    try:
        FaultPlan.from_dict(faults)
    except ParameterError as exc:
        raise ParameterError(f"{path}: {exc}") from None
    try:                            # the plant's own rule, against the plant's own wheels
        WheelFailure.from_dict({"plant": {"wheel_failure": faults.get("wheel_failure")}},
                               WheelParams.from_dict(plant_params).names)
    except ParameterError as exc:
        raise ParameterError(f"{path}: faults.wheel_failure: {exc}") from None
