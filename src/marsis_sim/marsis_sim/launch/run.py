"""Running a checked scenario: its domain id, its bag directory, its nodes, its end."""
from __future__ import annotations

import copy
import json
import signal
import subprocess
import time
from dataclasses import dataclass, field
from pathlib import Path

from .. import yamlio
from ..bag import run_record
from ..nodes import NODE_CLASSES
from ..params import ParameterError, deep_update
from .domain import acquire_domain_id
from .processes import (ForkServer, _Interrupted, _check_interrupted, _exit_words, _last_error,
                        _raise_interrupted, _set_stop_handlers, _start, _start_container, _stop, _stop_all, node_environment)
from .progress import Progress
from ..scenario.derived import (PLANT_COMMAND, PLANT_PARAMS_FILE, TRUTH_ATTITUDE, plant_parameters,  # noqa: F401
                                run_plan, scene_parameters, flight_software_additions)
from ..scenario.model import MODULES, NodeSpec, Scenario, check_run_name, default_command

# the scene before the flight software, whose command publisher opens the loop: it then sees
# the run from its first steps (it is never waited for)
START_ORDER = ("recorder", "plant", "faults", "disturbance", "scene", "sensors", "adcs")


@dataclass
class RunResult:
    code: int
    bag_dir: Path
    message: str
    wall_s: float
    #: each forked node's CPU time, user and system [s] (``node_start: fork``; not the others)
    cpu_s: dict = field(default_factory=dict)


def _shipped(name: str, spec: NodeSpec) -> bool:
    """Whether node ``name`` is a shipped node run as the launcher would run it (not a
    scenario's own ``command``)."""
    return name in MODULES and spec.command == default_command(name)


def unique_dir(parent: Path, name: str) -> Path:
    d = parent / name
    n = 1
    while d.exists():
        n += 1
        d = parent / f"{name}_{n}"
    return d


def _ros_args(spec: NodeSpec, run_params: Path) -> list[str]:
    args = ["--ros-args", "-r", f"__node:={spec.name}"]
    for f in spec.params + [run_params]:
        args += ["--params-file", str(f)]
    return args


def _bag_dir(sc: Scenario, bag_name: str | None) -> Path:
    """A new directory for the run's bag (and its launch/), named after the run."""
    name = check_run_name(bag_name, "bag_name") if bag_name is not None else sc.name
    try:
        sc.out_dir.mkdir(parents=True, exist_ok=True)
        bag_dir = unique_dir(sc.out_dir, name)
        (bag_dir / "launch").mkdir(parents=True)
    except OSError as exc:
        raise ParameterError(f"out_dir (or --out) {sc.out_dir}: the bag's directory cannot be created "
                             f"there ({exc.strerror})") from None
    return bag_dir


def _node_parameters(sc: Scenario, nodes: dict, bag_dir: Path, required: list[str]) -> tuple[dict, dict]:
    """The parameters the launcher adds for each node, and for all (``/**``)."""
    recorder = "recorder" in sc.nodes
    run_params = {"/**": {"ros__parameters": {"step_s": sc.step_s,
                                              **({"epoch_utc": sc.epoch_utc} if sc.epoch_utc else {})}}}
    node_run = {
        "plant": {"duration_s": sc.duration_s, "use_sim_time": False,
                  "loop": {"mode": sc.mode, "wait_for_recorder": recorder,
                           "required_inputs": required or [""]}},
        # the recorder logs each message at its step's simulation time (bag.stamps): no clock
        "recorder": {"bag_dir": str(bag_dir), "use_sim_time": False, "epoch_ns": sc.epoch_ns(),
                     "run_end_file": str(bag_dir / "launch" / run_record.END_FILE)},
        # stepped by the plant's messages (their step index and stamps), never by a clock: no
        # /clock subscription, two deliveries per step fewer (user controllers keep sim time)
        "adcs": {"use_sim_time": False},
        "disturbance": {"use_sim_time": False},
    }
    if sc.sensors == "flown":     # the flight software's datasheet: the sensors node's parameters
        node_run["sensors"] = {"use_sim_time": False}
    if "adcs" in sc.nodes:        # (and its timeline)
        node_run["adcs"].update(flight_software_additions(sc))
    # one message per step beside the plant's own topics: the run ends once the bag has them all
    step_topics = ["/marsis/adcs/status"] if "adcs" in sc.nodes else []
    if sc.faults:
        step_topics += _insert_faults(sc, nodes, node_run, controller="command" in required)
    node_run["plant"]["loop"]["recorded_step_topics"] = step_topics or [""]   # (no empty lists in ROS)
    if "scene" in sc.nodes:
        node_run["scene"] = scene_parameters(sc)
        from ..visual.scene import SceneParams
        node_run["plant"]["loop"]["sample_every_steps"] = SceneParams.from_dict(sc.merged["scene"]).every_steps(sc.step_s)
        # the scene's start-up (its imports, its vehicle) before step 0, never beside the run
        node_run["plant"]["loop"]["wait_for_sample_reader"] = True
    node_run["recorder"]["run_plan_json"] = json.dumps(run_plan(sc))
    return node_run, run_params


def write_plant_parameters(sc: Scenario, launch_dir: Path) -> Path:
    """``launch/plant.params.yaml``: every parameter the plant built its model from, beside the
    bag, so that the vehicle of a recorded run can be rebuilt (``marsis animate``)."""
    f = launch_dir / PLANT_PARAMS_FILE
    f.write_text("# the plant's parameters of this run (its files, overrides and the launcher's)\n" +
                 yamlio.dump(plant_parameters(sc), sort_keys=False))
    return f


def run_scenario(sc: Scenario, domain_id: int | None = None, quiet: bool = False,
                 bag_name: str | None = None, show_progress: bool = True,
                 fork_server: ForkServer | None = None) -> RunResult:
    """Run ``sc`` to the end; returns the exit code and the bag directory. ``quiet``: no
    output at all; ``show_progress=False``: no progress lines (``marsis launch --quiet``);
    ``fork_server``: one started already (the run owns it then; else one is started when a
    shipped node is to be forked)."""
    lock = None
    try:                     # nothing is written before the id is ours
        dom, lock = acquire_domain_id(domain_id if domain_id is not None else sc.domain_id)
        bag_dir = _bag_dir(sc, bag_name)
        lock.describe({"scenario": sc.name, "bag": str(bag_dir), "mode": sc.mode})
        launch_dir = bag_dir / "launch"
        write_plant_parameters(sc, launch_dir)
        required = sc.required_inputs if sc.required_inputs is not None else [
            n for n, present in (("command", "adcs" in sc.nodes or "controller" in sc.nodes),
                                 ("disturbance", "disturbance" in sc.nodes)) if present]
        nodes = dict(sc.nodes)
        node_run, run_params = _node_parameters(sc, nodes, bag_dir, required)
    except BaseException:
        if lock is not None:
            lock.close()
        if fork_server is not None:
            fork_server.discard()
        raise
    env = node_environment(dom)
    say = (lambda *a: None) if quiet else (lambda *a: print("[marsis launch]", *a, flush=True))
    procs: dict[str, subprocess.Popen] = {}     # node -> its process (composed nodes share one)
    logs = {}                                   # process log name -> open file
    order = [n for n in START_ORDER if n in nodes] + [n for n in nodes if n not in START_ORDER]
    composed = _composed(sc, nodes, order)

    def who(name: str) -> str:
        return f"the simulator's process (nodes {', '.join(composed)})" if name in composed else f"node '{name}'"
    t0 = time.monotonic()
    code, message, end = 0, "", "completed"
    previous = _set_stop_handlers(_raise_interrupted)
    progress, server = None, fork_server
    forked = [n for n in order if n not in composed and _shipped(n, nodes[n])] if sc.node_start == "fork" else []
    try:
        if forked and server is None:
            server = ForkServer(node_environment())
        elif not forked and server is not None:
            server.discard()
            server = None
        container = []
        for name in order:
            spec = nodes[name]
            node_p = deep_update(copy.deepcopy(node_run.get(name, {"use_sim_time": True})),
                                 spec.overrides)
            params = {name: {"ros__parameters": node_p}}
            params.update(run_params)
            pf = launch_dir / f"{name}.run.yaml"
            pf.write_text(yamlio.dump(params, sort_keys=False))
            if name not in composed:
                ours = name in NODE_CLASSES and _shipped(name, spec)   # a simulator node: holds stop signals
                cmd = spec.command + _ros_args(spec, pf)
                procs[name] = server.start(cmd, launch_dir / f"{name}.log", ours, env) if name in forked else \
                    _start(cmd, name, launch_dir, logs, env, ours)
                say(f"started {name} (pid {procs[name].pid})")
                _check_interrupted()             # (a signal during the fork may have been swallowed)
                continue
            container.append({"name": name, "ros_args": _ros_args(spec, pf)})
            if len(container) == len(composed):          # at its last node's turn in the order
                p = _start_container(container, launch_dir, logs, env)
                procs.update({n: p for n in composed})
                say(f"started {', '.join(composed)} in one process (pid {p.pid})")
                _check_interrupted()
        say(f"ROS_DOMAIN_ID={dom}, {sc.mode}, {sc.duration_s:g} s at {sc.step_s:g} s steps, bag {bag_dir}")
        progress = Progress(launch_dir / "plant.log", quiet or not show_progress, sc.wall_timeout_s, t0)
        code, message, end = _supervise(sc, procs, launch_dir, progress, who, composed, t0, server)
    except (KeyboardInterrupt, _Interrupted) as exc:
        signum = getattr(exc, "signum", signal.SIGINT)
        code, message, end = 128 + signum, f"interrupted by {signal.Signals(signum).name}", "interrupted"
    finally:
        # the shutdown runs to its end: a second Ctrl-C must not leave the recorder unclosed;
        # a signal now is remembered, and a run that had completed is then reported interrupted
        late_signal: list[int] = []
        _set_stop_handlers(lambda signum, _frame: late_signal.append(signum))
        if progress is not None:
            progress.done()
        try:
            try:
                run_record.write_end(launch_dir, end, message)     # for the recorder, into the bag
            except OSError:
                pass                          # (a full disk: the recorder says so itself)
            _stop_run(procs, code)
            if server is not None:
                server.close(launch_dir)
            for fh in logs.values():
                fh.close()
            lock.close()
        finally:
            for s, h in previous.items():
                signal.signal(s, h)
    if late_signal and code == 0:
        code, message = 128 + late_signal[0], f"interrupted by {signal.Signals(late_signal[0]).name} (at the end of the run)"
    code, message = _recover(bag_dir, code, message, say)
    if code:
        _tell_failure(procs, launch_dir, message, say)
        say(f"ERROR: {message}; bag kept at {bag_dir}")
    cpu = {n: p.cpu_s for n, p in procs.items() if n in forked and p.cpu_s is not None}
    return RunResult(code, bag_dir, message, time.monotonic() - t0, cpu)


def _supervise(sc: Scenario, procs: dict, launch_dir: Path, progress: Progress, who, composed, t0: float,
               server: ForkServer | None = None):
    """Wait for the plant to finish, a node to die, the fork server to die (its nodes get
    their parent-death stop) or the wall timeout: (code, message, end)."""
    def server_died():
        if server is not None and server.p.poll() is not None:
            return 1, (f"the node fork server (pid {server.p.pid}) {_exit_words(server.p.returncode)} before the "
                       f"end of the run; the nodes forked from it stopped with it"), "node_failed"
        return None
    while True:
        time.sleep(0.02)             # the plant's exit is seen within 20 ms
        _check_interrupted()
        progress.poll()
        if died := server_died():
            return died
        rc = procs["plant"].poll()
        if rc is not None:
            if rc != 0:
                why = _last_error(launch_dir / "plant.log", "plant")
                return server_died() or (1, f"{who('plant')} {_exit_words(rc)}{why}", "node_failed")
            return 0, "", "completed"
        dead = [(n, p.returncode) for n, p in procs.items()
                if p is not procs["plant"] and p.poll() is not None]
        if dead:     # (a node's status is known once the server has reaped it: a dead server is seen first)
            n, rc = dead[0]
            why = "" if n in composed else _last_error(launch_dir / f"{n}.log", n)
            return server_died() or (1, f"{who(n)} {_exit_words(rc)} before the end of the run{why}", "node_failed")
        if time.monotonic() - t0 > sc.wall_timeout_s:
            return 1, f"run exceeded wall_timeout_s = {sc.wall_timeout_s:g} s", "timed_out"


def _stop_run(procs: dict, code: int) -> None:
    """Every node but the recorder at once (each takes its own time to shut rclpy down), then
    the recorder, so that it drains what they sent last and closes the bag. A run that
    completed has nothing left to send (the plant saw its final step recorded): then all at
    once, the recorder still draining what is in flight."""
    unique = list({id(p): p for p in procs.values()}.values())
    if code == 0:
        _stop_all(unique)
    else:       # (a composed recorder stops with its process, draining last in it)
        _stop_all([p for p in unique if p is not procs.get("recorder")])
        if "recorder" in procs:
            _stop(procs["recorder"])


def _recover(bag_dir: Path, code: int, message: str, say) -> tuple[int, str]:
    """A bag the recorder did not close is recovered in place (never replaced by less)."""
    from ..bag.reader import BagError
    from ..bag.repair import needs_repair, repair
    if not needs_repair(bag_dir):
        return code, message
    message = message or "the recorder did not close the bag"
    try:
        n_kept = repair(bag_dir)
        say(f"recorder did not close the bag: recovered {n_kept} messages into {bag_dir}")
    except BagError as exc:
        say(f"recorder did not close the bag, and it could not be recovered: {exc}")
    return code or 1, message


def _tell_failure(procs: dict, launch_dir: Path, message: str, say) -> None:
    """The last lines of each failed node's log (and of the one the message names)."""
    shown = set()
    for n, p in procs.items():
        log = (launch_dir / f"{n}.log").resolve()
        if ((p.returncode not in (0, None, -signal.SIGINT)) or n in message) and log not in shown:
            shown.add(log)
            try:
                tail = log.read_text(errors="replace").splitlines()[-15:]
            except OSError:
                tail = []
            if tail:
                say(f"--- last lines of {log.name} ---\n" + "\n".join(tail))
            else:
                say(f"({log.name} is empty: the node printed nothing)")


def _composed(sc: Scenario, nodes: dict, order: list[str]) -> list[str]:
    """The nodes that share the container process under ``layout: composed``: the simulator's
    own nodes, each as the launcher would run it (not a scenario's own ``command``)."""
    if sc.layout != "composed":
        return []
    return [n for n in order if n in NODE_CLASSES and _shipped(n, nodes[n])]


def _insert_faults(sc: Scenario, nodes: dict, node_run: dict, controller: bool) -> list[str]:
    """Put the fault node between the flight software and the plant: the plant publishes its
    truth attitude on TRUTH_ATTITUDE and takes commands from PLANT_COMMAND; the controller
    keeps the standard topics; the recorder counts the truth for flow control. Returns the
    per-step topics this adds (the sensed attitude, and the controller's commands)."""
    f = dict(sc.faults)
    wf = f.pop("wheel_failure", None)
    # as one JSON string: ROS parameters have no empty lists, and read nan as a float
    nodes["faults"] = NodeSpec("faults", default_command("faults"), [],
                               {"faults_json": json.dumps(f), "loop_mode": sc.mode,
                                "wait_for_controller": controller})
    node_run["faults"] = {"use_sim_time": False}
    plant = node_run["plant"]
    plant["topics"] = {"attitude": TRUTH_ATTITUDE, "command": PLANT_COMMAND}
    if wf:
        plant["plant"] = {"wheel_failure": wf}
    node_run["recorder"]["progress_topic"] = TRUTH_ATTITUDE
    return ["/marsis/attitude"] + (["/marsis/wheel_cmd"] if controller else [])
