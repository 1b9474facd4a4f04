"""``marsis launch``: run a scenario with each node as its own OS process.

A scenario YAML names the nodes, their parameter files, the duration, step and mode, and
the output directory (and optionally ``required_inputs``, the plant inputs lock-step waits
for; by default ``command`` when an ``adcs`` or ``controller`` node runs, ``disturbance``
when a disturbance node does). The launcher

* gives the run its own ``ROS_DOMAIN_ID`` (a free one, held by a lock file in the system
  temp directory for the whole run) unless told one, and keeps discovery on this machine
  (``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``);
* starts the recorder first, then the plant, then the other nodes, with standard ROS
  arguments (``--ros-args --params-file ...``) and their output in ``<bag>/launch/<node>.log``;
* with ``layout: composed`` (or ``marsis launch --layout composed``) runs the simulator's own
  nodes (recorder, plant, faults, disturbance) in one process, ``nodes.container``, with the
  same arguments each (log ``sim.log``; ``<node>.log`` links to it), while the flight software
  and any user node keep their own processes: messages between the simulator's nodes then
  stay in the process, and the lock-step loop runs 1.2-1.6 times faster (README, Benchmarks);
* waits for the plant to finish the scenario, then stops every node with SIGINT (the
  recorder last, so it drains and closes the bag);
* if any node dies first, stops the run, names the node and its exit status, keeps the bag
  and returns non-zero.
"""
from __future__ import annotations

import copy
import ctypes
import fcntl
import os
import re
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from .nodes import NODE_CLASSES, NODE_STOP_SIGNALS
from .params import ParameterError, config_dir, deep_update, load_yaml, require
from .preflight import check_keys as _check_keys, check_node

MODULES = {**{name: module for name, (module, _cls) in NODE_CLASSES.items()},
           "adcs": "marsis_adcs.adcs_node"}


def _default_command(name: str) -> list[str]:
    """How the launcher runs a shipped node: its module, with this Python."""
    return [sys.executable, "-m", MODULES[name]]


START_ORDER = ("recorder", "plant", "faults", "disturbance", "adcs")
#: with faults, the plant's truth and command topics move and the fault node bridges them
TRUTH_ATTITUDE, PLANT_COMMAND = "/marsis/truth/attitude", "/marsis/faults/wheel_cmd"


@dataclass
class NodeSpec:
    name: str
    command: list[str]                   # executable and its arguments, before --ros-args
    params: list[Path]
    overrides: dict = field(default_factory=dict)


DOMAIN_IDS = (0, 101)           # the range ROS 2 recommends on Linux (Fast DDS ports)
SCENARIO_KEYS = ("name", "duration_s", "step_s", "mode", "out_dir", "params_dir", "nodes",
                 "required_inputs", "domain_id", "wall_timeout_s", "faults", "epoch_utc", "layout")
LAYOUTS = ("processes", "composed")
NODE_KEYS = ("params", "overrides", "command")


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
    faults: dict | None = None                 # the fault injection of issue #9 (sil/faults.py)
    epoch_utc: str | None = None               # None: the parameter files' (timing.yaml)
    layout: str = "processes"                  # or composed: the simulator's nodes in one process

    @classmethod
    def load(cls, path: str | Path, out_dir: str | Path | None = None) -> "Scenario":
        path = Path(path).resolve()
        d = load_yaml(path, "scenario file")
        _check_keys(path, d, SCENARIO_KEYS)
        base = path.parent
        for key in ("params_dir", "out_dir", "name"):
            if key in d and not isinstance(d[key], str):
                raise ParameterError(f"{path}: '{key}' = {d[key]!r}: allowed a string (a path)"
                                     if key != "name" else f"{path}: 'name' = {d[key]!r}: allowed a string")
        pdir = (base / d.get("params_dir", "../config")).resolve()
        nodes_d = d.get("nodes")
        if not isinstance(nodes_d, dict) or "plant" not in nodes_d:
            found = f" (it has: {', '.join(map(str, nodes_d))})" if isinstance(nodes_d, dict) else ""
            raise ParameterError(f"{path}: 'nodes' must be a mapping that includes 'plant'{found}")
        nodes = {}
        for name, nd in nodes_d.items():
            nd = nd or {}
            if not isinstance(nd, dict):
                raise ParameterError(f"{path}: node '{name}' must be a mapping of {', '.join(NODE_KEYS)}")
            _check_keys(path, nd, NODE_KEYS, ("nodes", str(name)))
            for key, want in (("params", list), ("command", list), ("overrides", dict)):
                if key in nd and not isinstance(nd[key], want):
                    raise ParameterError(f"{path}: 'nodes.{name}.{key}' = {nd[key]!r}: allowed "
                                         f"{'a list' if want is list else 'a mapping'}")
            if "params" in nd and not all(isinstance(f, str) for f in nd["params"]):
                raise ParameterError(f"{path}: 'nodes.{name}.params' = {nd['params']!r}: allowed a list of file names")
            if "command" in nd:
                cmd = [str(c) for c in nd["command"]]
                import shutil
                if not cmd or not (shutil.which(cmd[0]) or (Path(cmd[0]).is_file() and os.access(cmd[0], os.X_OK))):
                    raise ParameterError(f"{path}: 'nodes.{name}.command': executable "
                                         f"{cmd[0] if cmd else ''!r} not found (on PATH or as an executable file)")
            elif name in MODULES:
                cmd = _default_command(name)
            else:
                raise ParameterError(f"{path}: node '{name}' needs a 'command' (known nodes: "
                                     f"{sorted(MODULES)})")
            files = []
            for f in nd.get("params", []):
                # the scenario's own params_dir first, then the workspace's ros_ws/config, so
                # that a scenario copied elsewhere still finds the shipped files
                tried = [(pdir / f).resolve(), (config_dir() / f).resolve()]
                fp = next((c for c in tried if c.is_file()), None)
                if fp is None:
                    raise ParameterError(f"{path}: node '{name}': parameter file {f!r} not found in "
                                         f"{tried[0].parent} or {tried[1].parent}")
                load_yaml(fp)   # malformed YAML is reported now, not by a node later
                files.append(fp)
            nodes[name] = NodeSpec(name, cmd, files, nd.get("overrides") or {})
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
            from .physics.epoch import epoch_ns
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
            from .physics.spacecraft import WheelParams
            from .physics.wheel_failure import WheelFailure
            from .sil.faults import FaultPlan
            try:
                FaultPlan.from_dict(faults)
            except ParameterError as exc:
                raise ParameterError(f"{path}: {exc}") from None
            try:                            # the plant's own rule, against the plant's own wheels
                WheelFailure.from_dict({"plant": {"wheel_failure": faults.get("wheel_failure")}},
                                       WheelParams.from_dict(merged["plant"]).names)
            except ParameterError as exc:
                raise ParameterError(f"{path}: faults.wheel_failure: {exc}") from None
        layout = d.get("layout", "processes")
        if layout not in LAYOUTS:
            raise ParameterError(f"{path}: 'layout' = {layout!r}: allowed {', '.join(LAYOUTS)}")
        return cls(require(d, "name", kind=str), duration,
                   step, mode, out.resolve(), nodes,
                   require(d, "wall_timeout_s", 1.0, 1e6, default=3600.0),
                   None if dom is None else int(require(d, "domain_id", *DOMAIN_IDS, kind=int)), req,
                   faults or None, epoch, layout)


class DomainLock:
    """A held ``ROS_DOMAIN_ID``: an exclusive ``flock`` on ``marsis_ros_domain_<id>.lock`` in
    the system temp directory. The kernel drops the lock when its process dies, so a dead
    run's id is free again at once; :meth:`close` removes the file (while still holding it)."""

    def __init__(self, domain_id: int, path: Path, fh):
        self.domain_id, self.path, self._fh = domain_id, path, fh

    def close(self) -> None:
        if self._fh is None:
            return
        try:
            self.path.unlink(missing_ok=True)
        finally:
            self._fh.close()
            self._fh = None


def _try_lock(path: Path):
    """The locked file, or None when another process holds it. A file unlinked by its
    holder between our open and our lock is not the current one: try again on the new one."""
    while True:
        fh = open(path, "a")
        try:
            fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            fh.close()
            return None
        try:
            same = os.stat(path).st_ino == os.fstat(fh.fileno()).st_ino
        except FileNotFoundError:
            same = False
        if same:
            return fh
        fh.close()


def acquire_domain_id(preferred: int | None = None):
    """``(id, DomainLock)``: the ``preferred`` id if free (ParameterError when out of range or
    held by another run), else a free one in 1..100."""
    lock_dir = Path(tempfile.gettempdir())
    lo, hi = DOMAIN_IDS
    if preferred is not None and not (isinstance(preferred, int) and lo <= preferred <= hi):
        raise ParameterError(f"domain id {preferred!r}: allowed {lo}..{hi} (ROS_DOMAIN_ID)")
    ids = [preferred] if preferred is not None else list(range(1, 101))
    start = os.getpid() % len(ids)
    for i in ids[start:] + ids[:start]:
        path = lock_dir / f"marsis_ros_domain_{i}.lock"
        fh = _try_lock(path)
        if fh is not None:
            return i, DomainLock(i, path, fh)
    if preferred is not None:
        raise ParameterError(f"domain id {preferred}: held by another marsis run now "
                             f"({lock_dir / f'marsis_ros_domain_{preferred}.lock'}); choose another "
                             f"or leave it unset for a free one")
    raise ParameterError("no free ROS_DOMAIN_ID in 1..100: another marsis run holds each")


def unique_dir(parent: Path, name: str) -> Path:
    d = parent / name
    n = 1
    while d.exists():
        n += 1
        d = parent / f"{name}_{n}"
    return d


@dataclass
class RunResult:
    code: int
    bag_dir: Path
    message: str
    wall_s: float


STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)


class _Interrupted(Exception):
    def __init__(self, signum: int):
        super().__init__(signum)
        self.signum = signum


def _raise_interrupted(signum, _frame):
    raise _Interrupted(signum)


def _set_stop_handlers(handler) -> dict:
    """Install ``handler`` for SIGINT, SIGTERM and SIGHUP, whatever was inherited (a script's
    background job starts with SIGINT ignored); returns the previous handlers. Only the main
    thread can set handlers; elsewhere nothing changes."""
    import threading
    if threading.current_thread() is not threading.main_thread():
        return {}
    return {s: signal.signal(s, handler) for s in STOP_SIGNALS}


def _ros_args(spec: NodeSpec, run_params: Path) -> list[str]:
    args = ["--ros-args", "-r", f"__node:={spec.name}"]
    for f in spec.params + [run_params]:
        args += ["--params-file", str(f)]
    return args


def run_scenario(sc: Scenario, domain_id: int | None = None, quiet: bool = False,
                 bag_name: str | None = None, show_progress: bool = True) -> RunResult:
    """Run ``sc`` to the end; returns the exit code and the bag directory. ``quiet``: no
    output at all; ``show_progress=False``: no progress lines (``marsis launch --quiet``)."""
    dom, lock = acquire_domain_id(domain_id if domain_id is not None else sc.domain_id)
    try:                     # nothing is written before the id is ours
        sc.out_dir.mkdir(parents=True, exist_ok=True)
        bag_dir = unique_dir(sc.out_dir, bag_name or sc.name)
        launch_dir = bag_dir / "launch"
        launch_dir.mkdir(parents=True)
    except BaseException:
        lock.close()
        raise
    recorder = "recorder" in sc.nodes
    required = sc.required_inputs if sc.required_inputs is not None else [
        n for n, present in (("command", "adcs" in sc.nodes or "controller" in sc.nodes),
                             ("disturbance", "disturbance" in sc.nodes)) if present]
    run_params = {"/**": {"ros__parameters": {"step_s": sc.step_s,
                                              **({"epoch_utc": sc.epoch_utc} if sc.epoch_utc else {})}}}
    node_run = {
        "plant": {"duration_s": sc.duration_s, "use_sim_time": False,
                  "loop": {"mode": sc.mode, "wait_for_recorder": recorder,
                           "required_inputs": required or [""]}},
        "recorder": {"bag_dir": str(bag_dir), "use_sim_time": True},
        # stepped by the plant's messages (their step index and stamps), never by a clock: no
        # /clock subscription, two deliveries per step fewer (user controllers keep sim time)
        "adcs": {"use_sim_time": False},
        "disturbance": {"use_sim_time": False},
    }
    nodes = dict(sc.nodes)
    # one message per step beside the plant's own topics: the run ends once the bag has them all
    step_topics = ["/marsis/adcs/status"] if "adcs" in sc.nodes else []
    if sc.faults:
        step_topics += _insert_faults(sc, nodes, node_run, controller="command" in required)
    node_run["plant"]["loop"]["recorded_step_topics"] = step_topics or [""]   # (no empty lists in ROS)
    env = dict(os.environ, ROS_DOMAIN_ID=str(dom), ROS_AUTOMATIC_DISCOVERY_RANGE=os.environ.get(
        "ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST"), PYTHONUNBUFFERED="1",
        _ROS_WHEELS_BOOTSTRAP_COMPLETE=os.environ.get("_ROS_WHEELS_BOOTSTRAP_COMPLETE", "1"),
        # one BLAS thread per node unless the user says otherwise: the nodes' linear algebra is
        # tiny, and five thread pools starting at once on two cores slow the start-up
        OPENBLAS_NUM_THREADS=os.environ.get("OPENBLAS_NUM_THREADS", "1"))
    say = (lambda *a: None) if quiet else (lambda *a: print("[marsis launch]", *a, flush=True))
    procs: dict[str, subprocess.Popen] = {}     # node -> its process (composed nodes share one)
    logs = {}                                   # process log name -> open file
    order = [n for n in START_ORDER if n in nodes] + [n for n in nodes if n not in START_ORDER]
    composed = _composed(sc, nodes, order)

    def who(name: str) -> str:
        return f"the simulator's process (nodes {', '.join(composed)})" if name in composed else f"node '{name}'"
    t0 = time.monotonic()
    code, message = 0, ""
    previous = _set_stop_handlers(_raise_interrupted)
    progress = None
    try:
        container = []
        for name in order:
            spec = nodes[name]
            node_p = deep_update(copy.deepcopy(node_run.get(name, {"use_sim_time": True})),
                                 spec.overrides)
            params = {name: {"ros__parameters": node_p}}
            params.update(run_params)
            pf = launch_dir / f"{name}.run.yaml"
            pf.write_text(yaml.safe_dump(params, sort_keys=False))
            if name not in composed:
                ours = name in NODE_CLASSES and spec.command == _default_command(name)   # holds stop signals
                procs[name] = _start(spec.command + _ros_args(spec, pf), name, launch_dir, logs, env, ours)
                say(f"started {name} (pid {procs[name].pid})")
                continue
            container.append({"name": name, "ros_args": _ros_args(spec, pf)})
            if len(container) == len(composed):          # at its last node's turn in the order
                p = _start_container(container, launch_dir, logs, env)
                procs.update({n: p for n in composed})
                say(f"started {', '.join(composed)} in one process (pid {p.pid})")
        say(f"ROS_DOMAIN_ID={dom}, {sc.mode}, {sc.duration_s} s at {sc.step_s} s steps, bag {bag_dir}")
        progress = _Progress(launch_dir / "plant.log", quiet or not show_progress)
        while True:
            time.sleep(0.05)
            progress.poll()
            rc = procs["plant"].poll()
            if rc is not None:
                if rc != 0:
                    why = _last_error(launch_dir / "plant.log", "plant")
                    code, message = 1, f"{who('plant')} {_exit_words(rc)}{why}"
                break
            dead = [(n, p.returncode) for n, p in procs.items()
                    if p is not procs["plant"] and p.poll() is not None]
            if dead:
                n, rc = dead[0]
                why = "" if n in composed else _last_error(launch_dir / f"{n}.log", n)
                code, message = 1, f"{who(n)} {_exit_words(rc)} before the end of the run{why}"
                break
            if time.monotonic() - t0 > sc.wall_timeout_s:
                code, message = 1, f"run exceeded wall_timeout_s = {sc.wall_timeout_s} s"
                break
    except (KeyboardInterrupt, _Interrupted) as exc:
        signum = getattr(exc, "signum", signal.SIGINT)
        code, message = 128 + signum, f"interrupted by {signal.Signals(signum).name}"
    finally:
        # the shutdown runs to its end: a second Ctrl-C must not leave the recorder unclosed;
        # a signal now is remembered, and a run that had completed is then reported interrupted
        late_signal: list[int] = []
        _set_stop_handlers(lambda signum, _frame: late_signal.append(signum))
        if progress is not None:
            progress.done()
        try:
            # every node but the recorder at once (each takes its own time to shut rclpy
            # down), then the recorder, so that it drains what they sent last and closes the bag.
            # A run that completed has nothing left to send (the plant saw its final step
            # recorded): then all at once, the recorder still draining what is in flight.
            unique = list({id(p): p for p in procs.values()}.values())
            if code == 0:
                _stop_all(unique)
            else:       # (a composed recorder stops with its process, draining last in it)
                _stop_all([p for p in unique if p is not procs.get("recorder")])
                if "recorder" in procs:
                    _stop(procs["recorder"])
            for fh in logs.values():
                fh.close()
            lock.close()
        finally:
            for s, h in previous.items():
                signal.signal(s, h)
    if late_signal and code == 0:
        code, message = 128 + late_signal[0], f"interrupted by {signal.Signals(late_signal[0]).name} (at the end of the run)"
    from .bag.repair import needs_repair, repair
    if needs_repair(bag_dir):
        n_kept = repair(bag_dir)
        code = code or 1
        message = message or "the recorder did not close the bag"
        say(f"recorder did not close the bag: recovered {n_kept} messages into {bag_dir}")
    if code:
        shown = set()
        for n, p in procs.items():
            log = (launch_dir / f"{n}.log").resolve()
            if ((p.returncode not in (0, None, -signal.SIGINT)) or n in message) and log not in shown:
                shown.add(log)
                tail = log.read_text(errors="replace").splitlines()[-15:]
                say(f"--- last lines of {log.name} ---\n" + "\n".join(tail))
        say(f"ERROR: {message}; bag kept at {bag_dir}")
    return RunResult(code, bag_dir, message, time.monotonic() - t0)


def _composed(sc: Scenario, nodes: dict, order: list[str]) -> list[str]:
    """The nodes that share the container process under ``layout: composed``: the simulator's
    own nodes, each as the launcher would run it (not a scenario's own ``command``)."""
    if sc.layout != "composed":
        return []
    return [n for n in order if n in NODE_CLASSES and nodes[n].command == _default_command(n)]


def _start(cmd: list[str], log_name: str, launch_dir: Path, logs: dict, env: dict,
           hold_signals: bool = False) -> subprocess.Popen:
    logs[log_name] = open(launch_dir / f"{log_name}.log", "wb")
    return subprocess.Popen(cmd, env=env, stdout=logs[log_name], stderr=subprocess.STDOUT,
                            stdin=subprocess.DEVNULL, start_new_session=True,
                            preexec_fn=_die_with_launcher(os.getpid(), hold_signals))


def _start_container(entries: list[dict], launch_dir: Path, logs: dict, env: dict) -> subprocess.Popen:
    """``nodes.container`` with these nodes; its output in ``sim.log``, which each node's
    ``<node>.log`` links to (readers of ``plant.log`` find the plant's lines there)."""
    spec = launch_dir / "sim.container.yaml"
    spec.write_text(yaml.safe_dump({"nodes": entries}, sort_keys=False))
    for e in entries:
        (launch_dir / f"{e['name']}.log").symlink_to("sim.log")
    return _start([sys.executable, "-m", "marsis_sim.nodes.container", str(spec)], "sim", launch_dir, logs, env,
                  hold_signals=True)


def _insert_faults(sc: Scenario, nodes: dict, node_run: dict, controller: bool) -> list[str]:
    """Put the fault node between the flight software and the plant: the plant publishes its
    truth attitude on TRUTH_ATTITUDE and takes commands from PLANT_COMMAND; the controller
    keeps the standard topics; the recorder counts the truth for flow control. Returns the
    per-step topics this adds (the sensed attitude, and the controller's commands)."""
    f = dict(sc.faults)
    wf = f.pop("wheel_failure", None)
    import json      # as one JSON string: ROS parameters have no empty lists, and read nan as a float
    nodes["faults"] = NodeSpec("faults", _default_command("faults"), [],
                               {"faults_json": json.dumps(f), "loop_mode": sc.mode,
                                "wait_for_controller": controller})
    node_run["faults"] = {"use_sim_time": False}
    plant = node_run["plant"]
    plant["topics"] = {"attitude": TRUTH_ATTITUDE, "command": PLANT_COMMAND}
    if wf:
        plant["plant"] = {"wheel_failure": wf}
    node_run["recorder"]["progress_topic"] = TRUTH_ATTITUDE
    return ["/marsis/attitude"] + (["/marsis/wheel_cmd"] if controller else [])


def _last_error(log: Path, node: str) -> str:
    """``: <what>`` of the last ``[ERROR]`` or ``[FATAL]`` line the node logged (why it
    stopped), or nothing."""
    try:
        lines = log.read_text(errors="replace").splitlines()
    except OSError:
        return ""
    for line in reversed(lines):
        m = re.match(rf"\[ERROR\] \[[\d.]+\] \[{re.escape(node)}\]: (.*)|\[FATAL\] (.*)", line)
        if m:
            return f": {m[1] or m[2]}"
    return ""


def _exit_words(rc: int) -> str:
    """A node's exit in words: ``exited with status 2``, ``was killed by SIGKILL``."""
    if rc < 0:
        try:
            return f"was killed by {signal.Signals(-rc).name}"
        except ValueError:
            return f"was killed by signal {-rc}"
    return f"exited with status {rc}"


class _Progress:
    """The plant's progress lines (``progress: step k/N, ...``, every ``loop.progress_period_s``
    of wall time) shown while a run steps: one live line on a terminal, a plain line each
    otherwise, nothing when quiet."""

    PATTERN = re.compile(r"progress: step (\d+)/(\d+), t=([\d.]+) s, (\d+) steps/s(.*)$")
    WAITING = re.compile(r"waiting: (.*)$")

    def __init__(self, log: Path, quiet: bool):
        self.log, self.quiet, self.pos, self.live = log, quiet, 0, False
        self.tty = sys.stdout.isatty()
        self.next_check = 0.0

    def poll(self) -> None:
        now = time.monotonic()
        if self.quiet or now < self.next_check:
            return
        self.next_check = now + 0.25
        try:
            with open(self.log, "rb") as fh:
                fh.seek(self.pos)
                chunk = fh.read()
        except OSError:
            return
        cut = chunk.rfind(b"\n") + 1
        self.pos += cut
        for line in chunk[:cut].decode(errors="replace").splitlines():
            w = self.WAITING.search(line)
            if w:
                self.done()
                print(f"[marsis launch] plant waiting: {w[1]}", flush=True)
            m = self.PATTERN.search(line)
            if m:
                k, n, t, rate, rest = int(m[1]), int(m[2]), m[3], int(m[4]), m[5]
                left = (n - k) / max(rate, 1)
                text = (f"[marsis launch] step {k}/{n}  t={t} s  {rate} steps/s  "
                        f"{left:.0f} s left{rest.replace(', real-time', '; real time:')}")
                if self.tty:
                    print("\r" + text.ljust(78), end="", flush=True)
                    self.live = True
                else:
                    print(text, flush=True)

    def done(self) -> None:
        if self.live:
            print(flush=True)
            self.live = False


def _die_with_launcher(parent_pid: int, hold_signals: bool = False):
    """A ``preexec_fn``: the node gets SIGINT (its clean stop: the recorder closes its bag) when
    the launcher dies, even by SIGKILL (Linux ``prctl(PR_SET_PDEATHSIG)``). ``hold_signals``
    (a simulator node, which unblocks them in ``nodes.hold_stop_signals``): SIGINT and SIGTERM
    start blocked, so that a stop during the interpreter's start waits for the node's handler."""
    def setup():
        if hold_signals:
            signal.pthread_sigmask(signal.SIG_BLOCK, NODE_STOP_SIGNALS)
        try:
            ctypes.CDLL(None, use_errno=True).prctl(1, int(signal.SIGINT))     # PR_SET_PDEATHSIG
        except (OSError, AttributeError):
            return
        if os.getppid() != parent_pid:        # the launcher died before the call took effect
            os._exit(1)
    return setup


def _stop_all(ps: list, timeout_s: float = 10.0) -> None:
    """SIGINT to every process at once; SIGKILL to any still alive after ``timeout_s``."""
    live = [p for p in ps if p.poll() is None]
    for p in live:
        try:
            os.killpg(p.pid, signal.SIGINT)
        except ProcessLookupError:
            pass
    t_end = time.monotonic() + timeout_s
    for p in live:
        try:
            p.wait(timeout=max(0.0, t_end - time.monotonic()))
        except subprocess.TimeoutExpired:
            _stop(p, 0.0)


def _stop(p: subprocess.Popen, timeout_s: float = 10.0) -> None:
    if p.poll() is not None:
        return
    try:
        os.killpg(p.pid, signal.SIGINT)
        p.wait(timeout=timeout_s)
    except (subprocess.TimeoutExpired, ProcessLookupError):
        try:
            os.killpg(p.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        p.wait()
