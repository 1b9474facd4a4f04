"""Stopping a run from outside: SIGTERM, and SIGINT to a launcher that inherited SIGINT
ignored (a script's background job). Every node stops, the bag is closed, the exit code
says which signal."""
from __future__ import annotations

import os
import re
import signal
import subprocess
import time

import pytest
import yaml

from conftest import CONFIG, ROOT

pytestmark = pytest.mark.integration


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    with open(f"/proc/{pid}/stat") as fh:            # a zombie is gone for our purposes
        return fh.read().split()[2] != "Z"


@pytest.mark.parametrize("signum, ignore_sigint, layout", [(signal.SIGTERM, False, "processes"),
                                                        (signal.SIGINT, True, "processes"),
                                                        (signal.SIGTERM, False, "composed")])
def test_signal_stops_every_node_and_closes_the_bag(tmp_path, signum, ignore_sigint, layout):
    """Also with the simulator's nodes composed in one process (``layout: composed``)."""
    sc = yaml.safe_load((ROOT / "ros_ws/scenarios/paper_closed_loop_flex_2pct.yaml").read_text())
    sc.update(name="sig", duration_s=600.0, params_dir=str(CONFIG), layout=layout)
    f = tmp_path / "sig.yaml"
    f.write_text(yaml.safe_dump(sc))
    pre = (lambda: signal.signal(signal.SIGINT, signal.SIG_IGN)) if ignore_sigint else None
    p = subprocess.Popen([str(ROOT / ".venv/bin/marsis"), "launch", str(f), "--out", str(tmp_path / "bags")],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, preexec_fn=pre)
    lines = []
    for line in p.stdout:
        lines.append(line)
        if "ROS_DOMAIN_ID=" in line:
            break
    time.sleep(3.0)                                   # stepping by now
    p.send_signal(signum)
    out = "".join(lines) + p.communicate(timeout=60)[0]
    assert p.returncode == 128 + signum, out
    assert f"interrupted by {signal.Signals(signum).name}" in out
    pids = [int(x) for x in re.findall(r"started [\w, ]+ \(pid (\d+)\)", out)]
    assert len(pids) == (len(sc["nodes"]) if layout == "processes" else 2)   # every node, or the simulator's + the ADCS
    assert not [q for q in pids if _alive(q)]
    bag = tmp_path / "bags" / "sig"
    assert "did not close the bag" not in out          # closed by the recorder itself, not repaired
    assert "bag closed:" in (bag / "launch" / "recorder.log").read_text()
    meta = yaml.safe_load((bag / "metadata.yaml").read_text())["rosbag2_bagfile_information"]
    assert meta["message_count"] > 1000               # after 3 s of stepping
    # the bag says the run was interrupted, and when: summary, info, analyze --json, a verdict
    from conftest import marsis_cli
    from marsis_sim.bag.dataset import open_bag
    run = open_bag(bag).run
    name = signal.Signals(signum).name
    assert run["end"] == "interrupted" and run["end_detail"] == f"interrupted by {name}"
    assert run["planned_duration_s"] == 600.0 and 0 < run["recorded_steps"] < 6000
    told = (f"interrupted: interrupted by {name}; {run['recorded_steps']} of 6000 steps "
            f"({run['recorded_steps'] / 10:.10g} of 600 s)")
    for cmd in ("summary", "info", "analyze"):
        r = marsis_cli(cmd, str(bag))
        assert r.returncode == 0 and told in r.stdout, (cmd, r.stdout, r.stderr)
    r = marsis_cli("analyze", str(bag), "--json", str(tmp_path / "a.json"))
    import json
    a = json.loads((tmp_path / "a.json").read_text())["runs"][0]
    assert a["run"] == {"planned_duration_s": 600.0, "end": "interrupted", "end_detail": f"interrupted by {name}"}


def test_sigkill_of_the_launcher_leaves_no_node_and_the_next_command_reads_the_bag(tmp_path):
    """The launcher killed with SIGKILL mid-run (it cannot clean up): every node gets its
    parent-death signal and stops within 2 s; the recorder closes its bag, or, if it could not,
    the next `marsis summary` recovers it and says the bag is incomplete."""
    sc = yaml.safe_load((ROOT / "ros_ws/scenarios/paper_closed_loop_flex_2pct.yaml").read_text())
    sc.update(name="killed", duration_s=600.0, params_dir=str(CONFIG))
    f = tmp_path / "killed.yaml"
    f.write_text(yaml.safe_dump(sc))
    p = subprocess.Popen([str(ROOT / ".venv/bin/marsis"), "launch", str(f), "--out", str(tmp_path / "bags")],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    lines = []
    for line in p.stdout:
        lines.append(line)
        if "ROS_DOMAIN_ID=" in line:
            break
    pids = [int(x) for x in re.findall(r"started \w+ \(pid (\d+)\)", "".join(lines))]
    assert len(pids) == len(sc["nodes"]) == 5            # recorder, plant, disturbance, scene, adcs
    time.sleep(3.0)                                   # stepping by now
    p.kill()
    p.wait(timeout=10)
    t0 = time.monotonic()
    while [q for q in pids if _alive(q)] and time.monotonic() - t0 < 2.0:
        time.sleep(0.05)
    assert not [q for q in pids if _alive(q)], "a node outlived its launcher by 2 s"
    bag = tmp_path / "bags" / "killed"
    r = subprocess.run([str(ROOT / ".venv/bin/marsis"), "summary", str(bag)], capture_output=True,
                       text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    steps = int(re.search(r"simulated, (\d+) steps", r.stdout).group(1))
    assert steps > 10
    assert (bag / "metadata.yaml").is_file()


@pytest.fixture
def recorder_alone(tmp_path):
    """Start a recorder node as its own process on a domain of its own, as the launcher starts
    it (``_die_with_launcher``: the stop signals blocked until the node holds them): yields
    ``start(use_sim_time) -> (Popen, env)`` (output piped, text); the bag is ``tmp_path/bag``."""
    import sys
    from marsis_sim.launch import _die_with_launcher, acquire_domain_id
    dom, lock = acquire_domain_id()
    env = dict(os.environ, ROS_DOMAIN_ID=str(dom), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")

    def start(use_sim_time: bool):
        pf = tmp_path / "run.yaml"
        pf.write_text(yaml.safe_dump({"recorder": {"ros__parameters": {"bag_dir": str(tmp_path / "bag"),
                                                                       "use_sim_time": use_sim_time}}}))
        p = subprocess.Popen([sys.executable, "-m", "marsis_sim.nodes.recorder_node", "--ros-args",
                              "-r", "__node:=recorder", "--params-file", str(CONFIG / "recorder.yaml"),
                              "--params-file", str(pf)], env=env, stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT, text=True,
                             preexec_fn=_die_with_launcher(os.getpid(), hold_signals=True))
        started.append(p)
        return p, env
    started = []
    try:
        yield start
    finally:
        for p in started:               # (one that never stopped: the test has failed)
            if p.poll() is None:
                p.kill()
                p.wait()
        lock.close()


@pytest.mark.parametrize("delay_s", [0.2, 0.4])
def test_a_recorder_stopped_while_it_starts_still_closes_its_bag(tmp_path, recorder_alone, delay_s):
    """A run interrupted in its first second stops nodes that are still importing: a stop
    signal then is held (``nodes.hold_stop_signals``), and the recorder starts and closes a
    (nearly empty) bag rather than dying with a KeyboardInterrupt and leaving none (seen twice
    on a loaded machine: an interrupted ``marsis report`` left a bag directory with no bag)."""
    bag = tmp_path / "bag"
    p, _ = recorder_alone(True)
    time.sleep(delay_s)
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=30)
    assert p.returncode == 0, out
    assert "KeyboardInterrupt" not in out and "bag closed" in out
    assert (bag / "metadata.yaml").is_file()
    from marsis_sim.bag.reader import metadata
    n = metadata(bag)["message_count"]
    assert n == sum(t["message_count"] for t in metadata(bag)["topics_with_message_count"])   # closed whole


def test_a_simulator_node_starts_with_its_stop_signals_blocked_until_it_holds_them():
    """A stop that comes while the node's interpreter itself starts (before any handler of
    ours) would kill it silently, and a recorder then leaves no bag (seen: an interrupted
    ``marsis report`` left a bag directory with only its logs). The launcher starts a
    simulator node with SIGINT and SIGTERM blocked (pending, not lost) and nothing else;
    ``hold_stop_signals`` takes them over and unblocks them. A user's node is started as is."""
    import sys
    from marsis_sim.launch import _die_with_launcher
    code = ("import re\n"
            "blocked = lambda: int(re.search(r'SigBlk:\\s*(\\w+)', open('/proc/self/status').read())[1], 16)\n"
            "at_start = blocked()\n"
            "from marsis_sim.nodes import hold_stop_signals\n"
            "hold_stop_signals()\n"
            "print(at_start, blocked())\n")
    bit = lambda *sigs: sum(1 << (int(s) - 1) for s in sigs)   # noqa: E731  (SigBlk: bit n-1 is signal n)
    for hold, expected_at_start in ((True, bit(signal.SIGINT, signal.SIGTERM)), (False, 0)):
        r = subprocess.run([sys.executable, "-c", code], preexec_fn=_die_with_launcher(os.getpid(), hold),
                           capture_output=True, text=True, timeout=60)
        assert r.returncode == 0, r.stderr
        assert [int(x) for x in r.stdout.split()] == [expected_at_start, 0], (hold, r.stdout)


def test_the_recorder_drains_until_the_other_processes_writers_have_left(tmp_path, recorder_alone):
    """At a run's end every node gets its stop at once. A writer in another process that
    still sends (its last message 0.5 s after the stop, well past the recorder's 0.1 s of
    quiet) is waited for while it is on the graph: its message is in the bag."""
    import sys
    from marsis_sim.bag.dataset import open_bag
    rec, env = recorder_alone(False)
    wr = subprocess.Popen([sys.executable, str(ROOT / "tests/helpers/late_writer.py")], env=env,
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    assert wr.stdout.readline().strip() == "matched"    # the recorder found and subscribed the topic
    time.sleep(0.5)
    rec.send_signal(signal.SIGINT)
    wr.send_signal(signal.SIGINT)
    out_w, _ = wr.communicate(timeout=30)
    out_r, _ = rec.communicate(timeout=30)
    assert rec.returncode == 0 and "bag closed" in out_r, out_r
    assert "sent 999" in out_w, out_w
    data = [int(x) for x in open_bag(tmp_path / "bag")["/drain_test"]["data"]]
    assert len(data) > 2 and data[-1] == 999, data[-5:]


def test_a_signal_swallowed_by_a_fork_hook_still_stops_the_run(tmp_path):
    """A Ctrl-C that lands while ``subprocess`` forks a node runs the launcher's handler inside
    os.fork's at-fork hooks, which print its exception as 'Exception ignored' and go on: the
    launcher still sees it at its next safe point, stops every node and exits 130 (it lost it,
    and ran to the end with exit 0). Here a hook sends the SIGINT at the second fork."""
    sc = yaml.safe_load((ROOT / "ros_ws/scenarios/paper_closed_loop_flex_2pct.yaml").read_text())
    sc.update(name="fork_sig", duration_s=600.0, params_dir=str(CONFIG), node_start="exec")
    f = tmp_path / "fork_sig.yaml"
    f.write_text(yaml.safe_dump(sc))
    script = tmp_path / "go.py"
    script.write_text(f"""
import os, signal, sys
from marsis_sim.launch import Scenario, run_scenario
forks = []
def hook():
    forks.append(1)
    if len(forks) == 2:
        os.kill(os.getpid(), signal.SIGINT)
os.register_at_fork(after_in_parent=hook)
r = run_scenario(Scenario.load({str(f)!r}, {str(tmp_path / 'bags')!r}), quiet=True)
print("code", r.code, r.message)
sys.exit(0)
""")
    t0 = time.monotonic()
    p = subprocess.run([str(ROOT / ".venv/bin/python"), str(script)], capture_output=True, text=True, timeout=120)
    assert "Exception ignored" in p.stderr                    # the handler's exception was swallowed ...
    assert "code 130 interrupted by SIGINT" in p.stdout, p.stdout + p.stderr    # ... and the signal seen
    assert time.monotonic() - t0 < 60                         # not the 600 s run
    assert (tmp_path / "bags" / "fork_sig" / "metadata.yaml").is_file()


def test_a_handled_keyboard_interrupt_in_string_code_keeps_the_exit_status(tmp_path):
    """CPython run with ``-m`` kills itself with SIGINT at exit when a KeyboardInterrupt ever
    ended code run from a string (every dataclass is made so), even one caught: an interrupted
    ``marsis report`` said so and exited -2, not 130. :func:`marsis_sim.cli.exit_with` exits
    with the command's status; a plain ``sys.exit`` (the control) shows the behaviour."""
    import sys
    pkg = tmp_path / "kimod"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "__main__.py").write_text("""
import sys
from marsis_sim.cli import exit_with
try:
    exec("raise KeyboardInterrupt")
except KeyboardInterrupt:
    pass
if sys.argv[1:] == ["plain"]:
    sys.exit(130)
exit_with(130)
""")
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(tmp_path), os.environ.get("PYTHONPATH", "")]))
    run = lambda *a: subprocess.run([sys.executable, "-m", "kimod", *a], env=env, capture_output=True).returncode  # noqa: E731
    assert run("plain") == -signal.SIGINT
    assert run() == 130
