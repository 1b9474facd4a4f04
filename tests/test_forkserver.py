"""The node fork server (launch.forkserver): a forked node is the process ``subprocess.Popen``
would have made (own pid, session and process group, its log, its command line in ``ps``,
its exit status, the stop signals held for a simulator node, SIGINT when its parent dies),
it carries nothing of the simulator into the flight software's process, and a run started
by forks records the same bag as one started by fresh interpreters."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import time

import pytest
import yaml

from conftest import CONFIG, SCENARIOS


def _server(tmp_path, modules: dict[str, str]):
    """A fork server whose children can import the test's ``modules`` (name -> source)."""
    from marsis_sim.launch.processes import ForkServer
    lib = tmp_path / "lib"
    lib.mkdir(exist_ok=True)
    for name, src in modules.items():
        (lib / f"{name}.py").write_text(textwrap.dedent(src))
    return ForkServer(_env(tmp_path))


def _env(tmp_path, **more):
    return dict(os.environ, PYTHONPATH=f"{tmp_path / 'lib'}:{os.environ.get('PYTHONPATH', '')}", PYTHONUNBUFFERED="1",
                **more)


def _wait_for(path, text, timeout_s=20.0):
    t_end = time.monotonic() + timeout_s
    while time.monotonic() < t_end:
        if path.exists() and text in path.read_text():
            return path.read_text()
        time.sleep(0.02)
    raise AssertionError(f"{text!r} not in {path}: {path.read_text() if path.exists() else '(no file)'}")


def test_a_forked_node_is_a_process_of_its_own_with_its_status(tmp_path):
    s = _server(tmp_path, {
        "probe": """
            import os, signal, sys, time
            blocked = signal.pthread_sigmask(signal.SIG_BLOCK, [])
            print("ARGS", sys.argv[1:], "SID", os.getsid(0), "PGID", os.getpgid(0), "PPID", os.getppid(),
                  "HELD", signal.SIGINT in blocked and signal.SIGTERM in blocked, flush=True)
            print("SIM", sorted(m for m in sys.modules if m.split(".")[0] in ("marsis_sim", "marsis_adcs")), flush=True)
            print("ENV", os.environ.get("MARSIS_PROBE"), flush=True)
            sys.exit(int(sys.argv[1]))
        """,
        "sleeper": """
            import time
            print("up", flush=True)
            time.sleep(60)
        """})
    try:
        log = tmp_path / "probe.log"
        p = s.start([sys.executable, "-m", "probe", "3", "--ros-args", "-r", "__node:=probe"], log, hold_signals=True,
                    env=_env(tmp_path, MARSIS_PROBE="x7"))
        assert p.wait(timeout=20) == 3 and p.poll() == 3 and p.returncode == 3
        out = log.read_text()
        assert f"ARGS ['3', '--ros-args', '-r', '__node:=probe'] SID {p.pid} PGID {p.pid} PPID {s.p.pid} HELD True" in out
        assert "SIM []" in out                 # the server imports nothing of the simulator
        assert "ENV x7" in out                 # the request's environment (the run's domain id), not the server's
        q = s.start([sys.executable, "-m", "probe", "0"], tmp_path / "q.log", hold_signals=False, env=_env(tmp_path))
        assert q.wait(timeout=20) == 0 and "HELD False" in (tmp_path / "q.log").read_text()
        r = s.start([sys.executable, "-m", "sleeper", "--marker", str(tmp_path)], tmp_path / "r.log", False, _env(tmp_path))
        _wait_for(tmp_path / "r.log", "up")
        cmdline = open(f"/proc/{r.pid}/cmdline").read()
        assert cmdline.startswith(f"{sys.executable} -m sleeper --marker {tmp_path}"), cmdline
        assert r.poll() is None
        with pytest.raises(subprocess.TimeoutExpired):
            r.wait(timeout=0.1)
        os.killpg(r.pid, signal.SIGKILL)       # its own group, as the launcher stops it
        assert r.wait(timeout=10) == -signal.SIGKILL
    finally:
        s.close()
    assert s.p.returncode == 0


def test_a_node_gets_sigint_when_the_server_dies_and_a_bad_module_is_its_own_failure(tmp_path):
    s = _server(tmp_path, {
        "stopper": """
            import signal, sys, time
            def stop(signum, _frame):
                print("stopped by", signal.Signals(signum).name, flush=True)
                sys.exit(0)
            signal.signal(signal.SIGINT, stop)
            print("up", flush=True)
            time.sleep(60)
        """,
        "broken": "raise ImportError('a planted failure')\n"})
    try:
        with pytest.raises(RuntimeError, match=r"cannot start stopper: the node's process ended as it started: "
                                               r"FileNotFoundError: .*no_such_dir/s.log"):
            s.start([sys.executable, "-m", "stopper"], tmp_path / "no_such_dir" / "s.log", False, _env(tmp_path))
        b = s.start([sys.executable, "-m", "broken"], tmp_path / "b.log", False, _env(tmp_path))
        assert b.wait(timeout=20) == 1
        assert "ImportError: a planted failure" in (tmp_path / "b.log").read_text()
        p = s.start([sys.executable, "-m", "stopper"], tmp_path / "p.log", False, _env(tmp_path))
        _wait_for(tmp_path / "p.log", "up")
        s.p.kill()                             # as when the launcher is killed: the server goes first
        _wait_for(tmp_path / "p.log", "stopped by SIGINT", timeout_s=5.0)
        assert p.wait(timeout=5) == 1          # its status went with the server: reported as 1
    finally:
        s.close()


def test_a_server_that_cannot_import_its_libraries_says_why(tmp_path):
    from marsis_sim.launch.processes import ForkServer
    lib = tmp_path / "shadow"
    lib.mkdir()
    (lib / "rclpy.py").write_text("raise ImportError('a planted broken rclpy')\n")
    s = ForkServer(dict(os.environ, PYTHONPATH=f"{lib}:{os.environ.get('PYTHONPATH', '')}"))
    with pytest.raises(RuntimeError, match=r"cannot start probe: the node fork server ended: "
                                           r"ImportError: a planted broken rclpy"):
        s.start([sys.executable, "-m", "probe"], tmp_path / "p.log", False, dict(os.environ))
    s.close(tmp_path)
    assert "a planted broken rclpy" in (tmp_path / "forkserver.log").read_text()


def _two_s(tmp_path, name, **changes):
    sc = yaml.safe_load((SCENARIOS / "paper_closed_loop_flex_2pct.yaml").read_text())
    sc.update(name=name, duration_s=2.0, params_dir=str(CONFIG), **changes)
    f = tmp_path / f"{name}.yaml"
    f.write_text(yaml.safe_dump(sc))
    return f


def test_a_run_of_forked_nodes_records_the_bag_of_fresh_interpreters(tmp_path):
    """The same 2 s closed loop, nodes forked and nodes exec'd: the same messages, to the
    byte, on every topic the run's simulation decides (the log time of each is its step's time
    in both), the scene and /tf included (their CDR padding zeroed: rclpy's serialiser leaves
    it as its buffer held it). Left out: the topics that carry the wall clock by nature (log
    lines, parameter events, the recorder's own status)."""
    from marsis_sim.bag.reader import decoded
    from marsis_sim.launch import Scenario, run_scenario
    from mcap.reader import make_reader
    bags = {}
    for start in ("fork", "exec"):
        res = run_scenario(Scenario.load(_two_s(tmp_path, start, node_start=start), tmp_path / "bags"), quiet=True)
        assert res.code == 0, res.message
        bags[start] = res.bag_dir
        assert not (res.bag_dir / "launch" / "forkserver.log").exists()     # the server said nothing
        if start == "fork":      # each node's CPU time, from the server's wait4: an interpreter's start at least
            assert sorted(res.cpu_s) == ["adcs", "disturbance", "plant", "recorder", "scene"]
            assert all(0.02 < t < 30 for t in res.cpu_s.values()), res.cpu_s
        else:
            assert res.cpu_s == {}

    def messages(bag):
        out = {}
        with open(next(bag.glob("*.mcap")), "rb") as fh:
            for _schema, ch, m in make_reader(fh).iter_messages():
                if ch.topic not in ("/rosout", "/parameter_events", "/marsis/recorder/status"):
                    out.setdefault(ch.topic, []).append((m.log_time, m.data))
        return out
    a, b = messages(bags["fork"]), messages(bags["exec"])
    assert sorted(a) == sorted(b)
    assert {"/marsis/scene", "/tf", "/marsis/attitude", "/marsis/state_sample"} <= set(a)
    for topic in a:
        assert a[topic] == b[topic], topic
    assert len(a["/marsis/attitude"]) == 21 and len(a["/marsis/scene"]) == 2
    assert [m.step for m in decoded(bags["fork"], topics=["/marsis/attitude"])["/marsis/attitude"]] == list(range(21))


def test_node_start_is_checked(tmp_path):
    from marsis_sim.launch import Scenario
    from marsis_sim.params import ParameterError
    with pytest.raises(ParameterError, match=r"'node_start' = 'spawn': allowed fork, exec"):
        Scenario.load(_two_s(tmp_path, "bad", node_start="spawn"))


def test_a_killed_fork_server_stops_the_run_and_says_so(tmp_path):
    """SIGKILL to the fork server mid-run: its nodes get their parent-death SIGINT, the launcher
    says which process ended, the recorder closes the bag (the run's end: node failed)."""
    import re
    import threading
    from marsis_sim.bag.dataset import open_bag
    from marsis_sim.launch import Scenario, run_scenario
    from marsis_sim.launch.processes import ForkServer
    f = _two_s(tmp_path, "killed_server")
    sc = yaml.safe_load(f.read_text())
    sc["duration_s"] = 600.0
    f.write_text(yaml.safe_dump(sc))
    bags = tmp_path / "bags"

    def killer():
        log = bags / "killed_server" / "launch" / "plant.log"
        t_end = time.monotonic() + 60
        while time.monotonic() < t_end and not (log.exists() and "start gate open" in log.read_text()):
            time.sleep(0.05)
        time.sleep(1.0)
        for pid in filter(str.isdigit, os.listdir("/proc")):      # this run's recorder: its parent
            try:
                cmd = open(f"/proc/{pid}/cmdline").read()
                stat = open(f"/proc/{pid}/stat").read()
            except OSError:
                continue
            if "marsis_sim.nodes.recorder_node" in cmd and str(bags) in cmd:
                ppid = int(stat[stat.rfind(")") + 2:].split()[1])
                assert str(ForkServer.SCRIPT) in open(f"/proc/{ppid}/cmdline").read()
                os.kill(ppid, signal.SIGKILL)
                return
    th = threading.Thread(target=killer)
    th.start()
    res = run_scenario(Scenario.load(f, bags), quiet=True)
    th.join()
    assert res.code == 1
    assert re.fullmatch(r"the node fork server \(pid \d+\) was killed by SIGKILL before the end of the run; "
                        r"the nodes forked from it stopped with it", res.message), res.message
    run = open_bag(res.bag_dir).run
    assert run["end"] == "node_failed" and 0 < run["recorded_steps"] < 6000
