"""``layout: composed``: the simulator's nodes (recorder, plant, disturbance) in one process
(``nodes.container``), the flight software in its own. The same bag to the byte as with every
node in its own process; a dead flight software handled as there (signals:
test_launcher_signals)."""
from __future__ import annotations

import re
from pathlib import Path

import pytest
import yaml

from test_loop_integration import DATA_TOPICS, N, launch, scenario

pytestmark = pytest.mark.integration


def payloads(bag_dir):
    from marsis_sim.bag.reader import raw_messages
    out: dict[str, list] = {}
    for topic, _t, data in raw_messages(bag_dir, topics=DATA_TOPICS):
        out.setdefault(topic, []).append(data)
    return out


def test_composed_run_records_the_same_bag_as_separate_processes(tmp_path):
    shm = Path("/dev/shm")
    before = set(p.name for p in shm.iterdir()) if shm.is_dir() else set()
    sep = launch(scenario(tmp_path, "separate"), tmp_path)
    comp = launch(scenario(tmp_path, "composed", layout="composed"), tmp_path)
    assert sep.code == 0 and comp.code == 0, (sep.message, comp.message)
    a, b = payloads(sep.bag_dir), payloads(comp.bag_dir)
    for topic in DATA_TOPICS:
        assert len(b[topic]) == N + 1 and a[topic] == b[topic], topic
    d = comp.bag_dir / "launch"
    spec = yaml.safe_load((d / "sim.container.yaml").read_text())
    assert [e["name"] for e in spec["nodes"]] == ["recorder", "plant", "disturbance"]
    assert (d / "plant.log").is_symlink() and (d / "plant.log").resolve() == (d / "sim.log").resolve()
    assert not (d / "adcs.log").is_symlink()                 # the flight software: its own process
    log = (d / "sim.log").read_text()
    assert f"run complete: {N} steps" in log and "bag closed:" in log.splitlines()[-1]
    assert "integrator=etdrk4-c" in log and "Traceback" not in log
    if shm.is_dir():
        # segments this test's runs left: new since it began and mapped by no live process (a
        # run of another suite on the machine keeps its own segments mapped while it lives)
        live = mapped_shm()
        left = sorted(p.name for p in shm.iterdir() if "fastrtps" in p.name and p.name not in before
                      and p.name not in live)
        assert left == []


def mapped_shm() -> set[str]:
    """The /dev/shm files that some live process maps or holds open."""
    import os
    names = set()
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            for line in Path(f"/proc/{pid}/maps").read_text().splitlines():
                if "/dev/shm/" in line:
                    names.add(line.rsplit("/dev/shm/", 1)[1].split()[0])
            for fd in Path(f"/proc/{pid}/fd").iterdir():
                t = os.readlink(fd)
                if t.startswith("/dev/shm/"):
                    names.add(t[len("/dev/shm/"):])
        except OSError:
            continue
    return names


def test_a_dead_controller_stops_a_composed_run_and_keeps_the_bag(tmp_path):
    from marsis_sim.bag.reader import decoded
    res = launch(scenario(tmp_path, "dies", adcs=False, controller=["--after", "30", "--then", "exit"],
                          layout="composed"), tmp_path)
    assert res.code != 0
    assert "node 'controller' exited with status 7 before the end of the run" in res.message
    att = decoded(res.bag_dir, topics=["/marsis/attitude"])["/marsis/attitude"]
    assert [m.step for m in att] == list(range(31))


def test_a_bad_layout_is_named_with_the_allowed_values(tmp_path):
    from marsis_sim.launch import Scenario
    from marsis_sim.params import ParameterError
    with pytest.raises(ParameterError, match=r"'layout' = 'compose': allowed processes, composed"):
        Scenario.load(scenario(tmp_path, "bad", layout="compose"))


@pytest.mark.parametrize("spec, message", [
    ({"nodes": []}, "'nodes' must be a non-empty list"),
    ({"nodes": [{"name": "adcs", "ros_args": []}]}, "node 'adcs': allowed"),
    ({"nodes": [{"name": "plant", "ros_args": "--ros-args"}]}, "'ros_args' must be a list of strings"),
])
def test_container_file_errors_name_the_field(spec, message):
    from marsis_sim.nodes.container import factories
    from marsis_sim.params import ParameterError
    with pytest.raises(ParameterError, match=re.escape(message)):
        factories(spec)


def test_a_killed_simulator_process_is_named_and_its_bag_recovered(tmp_path):
    """SIGKILL to the composed process: the launcher names it with its nodes, ends the run
    non-zero and recovers the bag its recorder could not close."""
    import signal
    import threading
    import time
    from marsis_sim.bag.reader import metadata
    f = scenario(tmp_path, "killed", layout="composed")
    sc = yaml.safe_load(f.read_text())
    sc["duration_s"] = 600.0
    f.write_text(yaml.safe_dump(sc))

    def kill_later():
        d = tmp_path / "bags" / "killed" / "launch"
        t_end = time.monotonic() + 60
        while time.monotonic() < t_end:
            log = d / "sim.log"
            if log.is_file() and "progress: step" in log.read_text():
                break
            time.sleep(0.1)
        time.sleep(2.0)                  # a few chunks of the bag written by then
        import subprocess
        subprocess.run(["pkill", "-KILL", "-f", f"marsis_sim.nodes.container {d}"])
    threading.Thread(target=kill_later, daemon=True).start()
    res = launch(f, tmp_path)
    assert res.code == 1
    assert res.message == ("the simulator's process (nodes recorder, plant, disturbance) was killed by "
                           f"{signal.Signals.SIGKILL.name}")
    assert metadata(res.bag_dir)["message_count"] > 1000      # recovered, all but its last chunk
