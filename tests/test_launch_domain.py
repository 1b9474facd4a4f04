"""The run's ROS_DOMAIN_ID (issue #7, point 3), and the recorder's drain (point 6)."""
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest
import yaml

from conftest import CONFIG, ROOT, marsis_cli



def short_scenario(tmp_path: Path, duration_s=0.5) -> Path:
    sc = {"name": "short", "duration_s": duration_s, "step_s": 0.01, "params_dir": str(CONFIG),
          "nodes": {"recorder": {"params": ["recorder.yaml"]},
                    "plant": {"params": ["timing.yaml", "spacecraft.yaml", "orbit.yaml", "plant.yaml",
                                         "booms_calibrated.yaml", "vehicle.yaml"]},
                    "disturbance": {"params": ["timing.yaml", "disturbance.yaml"]},
                    "adcs": {"params": ["timing.yaml", "spacecraft.yaml", "adcs_inertia_predictive.yaml", "adcs.yaml"]}}}
    f = tmp_path / "short.yaml"
    f.write_text(yaml.safe_dump(sc))
    return f


def marsis(*args):
    return marsis_cli(*args)


def test_explicit_domain_id_out_of_range_is_one_line_and_writes_nothing(tmp_path):
    out = tmp_path / "bags"
    r = marsis("launch", str(short_scenario(tmp_path)), "--out", str(out), "--domain-id", "300")
    assert r.returncode == 2
    assert r.stderr.strip().splitlines() == ["marsis: error: domain id 300: allowed 0..101 (ROS_DOMAIN_ID)"]
    assert not out.exists()


def test_a_domain_id_held_by_another_run_is_one_line_and_a_dead_runs_lock_is_reclaimed(tmp_path):
    from marsis_sim.launch import acquire_domain_id
    dom, lock = acquire_domain_id(57)            # another run holds 57
    out = tmp_path / "bags"
    try:
        r = marsis("launch", str(short_scenario(tmp_path)), "--out", str(out), "--domain-id", "57")
        assert r.returncode == 2
        lines = r.stderr.strip().splitlines()
        assert len(lines) == 1 and re.match(r"marsis: error: domain id 57: held by another marsis run", lines[0])
        assert not out.exists()
    finally:
        lock.close()
    assert not (Path(tempfile.gettempdir()) / "marsis_ros_domain_57.lock").exists()   # removed
    # a run killed while holding an id: the kernel drops its lock, the next run takes the id
    code = ("import sys, os; sys.path.insert(0, %r); from marsis_sim.launch import acquire_domain_id; "
            "d, l = acquire_domain_id(58); print('held', flush=True); os.kill(os.getpid(), 9)"
            % str(Path(__import__("marsis_sim").__file__).resolve().parents[1]))
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert "held" in p.stdout and p.returncode == -9
    d, lock = acquire_domain_id(58)
    assert d == 58
    lock.close()


@pytest.mark.integration
def test_run_ends_promptly_after_its_last_step(tmp_path):
    """The recorder drains until 0.3 s of silence; its own 5 Hz status topic no longer counts
    as traffic, so a 0.5 s run does not pay the 5 s drain cap (it took 8.5 s before)."""
    from marsis_sim.launch import Scenario, run_scenario
    res = run_scenario(Scenario.load(short_scenario(tmp_path), tmp_path / "bags"), quiet=True)
    assert res.code == 0, res.message
    rec = (res.bag_dir / "launch" / "recorder.log").read_text()
    assert "bag closed" in rec
    assert res.wall_s < 6.0, res.wall_s
    lock_files = [p for p in Path(tempfile.gettempdir()).glob("marsis_ros_domain_*.lock")
                  if p.stat().st_mtime > os.stat(res.bag_dir).st_mtime]
    assert not lock_files                          # the run removed its lock file


def test_a_scenario_copied_elsewhere_finds_the_workspace_parameter_files(tmp_path):
    """``params_dir: ../config`` of a shipped scenario copied to another directory: the files
    are taken from the workspace's ros_ws/config; a file found in neither place is named."""
    from marsis_sim.launch import Scenario
    from marsis_sim.params import ParameterError
    src = (ROOT / "ros_ws/scenarios/paper_closed_loop_flex_2pct.yaml").read_text()
    f = tmp_path / "mine.yaml"
    f.write_text(src)
    sc = Scenario.load(f, tmp_path / "bags")
    assert sc.nodes["plant"].params[0] == (CONFIG / "timing.yaml").resolve()
    f.write_text(src.replace("vehicle_calibrated.yaml]", "vehicle_calibrated.yaml, extra_gains.yaml]"))
    with pytest.raises(ParameterError, match=r"'extra_gains.yaml' not found in .* or .*ros_ws/config"):
        Scenario.load(f, tmp_path / "bags")


@pytest.mark.parametrize("edit, message", [
    (("duration_s: 100.0", "durration_s: 100.0"),
     r"mine.yaml:9: unknown key 'durration_s': did you mean 'duration_s'\?"),
    (("plant: {params:", "plant: {parms:"),
     r"mine.yaml:\d+: unknown key 'nodes.plant.parms': did you mean 'nodes.plant.params'\?"),
    (("duration_s: 100.0", "duration_s: 0"), r"'duration_s' = 0.* positive whole number of steps"),
    (("duration_s: 100.0", "duration_s: 100.05"), r"'duration_s' = 100.05 must be a positive whole number"),
])
def test_scenario_keys_and_duration_are_checked_before_anything_runs(tmp_path, edit, message):
    from marsis_sim.launch import Scenario
    from marsis_sim.params import ParameterError
    src = (ROOT / "ros_ws/scenarios/paper_closed_loop_flex_2pct.yaml").read_text()
    assert edit[0] in src
    f = tmp_path / "mine.yaml"
    f.write_text(src.replace(edit[0], edit[1]))
    with pytest.raises(ParameterError, match=message):
        Scenario.load(f, tmp_path / "bags")
    assert not (tmp_path / "bags").exists()


@pytest.mark.integration
def test_progress_lines_while_stepping_and_quiet_silences_them(tmp_path):
    """Not on a terminal, `marsis launch` prints a plain progress line each time the plant
    reports (every loop.progress_period_s of wall time): step, simulated time, rate, time
    left; `--quiet` prints none and still the summary."""
    f = short_scenario(tmp_path, duration_s=3.0)
    sc = yaml.safe_load(f.read_text())
    sc["nodes"]["plant"]["overrides"] = {"loop": {"progress_period_s": 0.1}}
    f.write_text(yaml.safe_dump(sc))
    r = marsis("launch", str(f), "--out", str(tmp_path / "a"))
    assert r.returncode == 0, r.stderr
    lines = [ln for ln in r.stdout.splitlines() if re.match(r"\[marsis launch\] step \d+/300 ", ln)]
    assert len(lines) >= 2, r.stdout
    assert re.search(r"t=[\d.]+ s  [\d.]+ steps/s  \d+ s left", lines[0])
    assert "MARSIS run summary" in r.stdout
    assert re.search(r"stepping        : 300 steps in [\d.]+ s wall \([\d.]+ steps/s\); late 0, missing 0, "
                     r"stale 0", r.stdout), r.stdout                    # the loop's statistics
    q = marsis("launch", str(f), "--out", str(tmp_path / "b"), "--quiet")
    assert q.returncode == 0 and "/300 " not in q.stdout
    assert "MARSIS run summary" in q.stdout


@pytest.mark.integration
def test_a_waiting_plant_says_what_it_waits_for(tmp_path):
    """A scenario that requires a command but runs no controller: before its start timeout the
    plant says, every 2 s, what its start gate waits for, and the launcher shows it; the run
    then fails naming it."""
    f = short_scenario(tmp_path)
    sc = yaml.safe_load(f.read_text())
    del sc["nodes"]["adcs"]
    sc["required_inputs"] = ["command", "disturbance"]
    sc["nodes"]["plant"]["overrides"] = {"loop": {"start_timeout_s": 5.0}}
    f.write_text(yaml.safe_dump(sc))
    r = marsis("launch", str(f), "--out", str(tmp_path / "bags"))
    assert r.returncode == 1
    assert "[marsis launch] plant waiting: no publisher on /marsis/wheel_cmd" in r.stdout, r.stdout
    assert "node 'plant' exited with status 3" in r.stdout


def test_marsis_check_runs_the_pre_flight_alone(tmp_path):
    ok = marsis("check", str(ROOT / "ros_ws/scenarios/paper_closed_loop_flex_2pct.yaml"))
    assert ok.returncode == 0 and "ok: paper_closed_loop_flex_2pct, 1000 steps of 0.1 s" in ok.stdout
    f = tmp_path / "bad.yaml"
    f.write_text((ROOT / "ros_ws/scenarios/paper_closed_loop_flex_2pct.yaml").read_text()
                 .replace("step_s: 0.1", "stepp_s: 0.1"))
    bad = marsis("check", str(f))
    assert bad.returncode == 2 and "did you mean 'step_s'?" in bad.stderr
    assert len(bad.stderr.strip().splitlines()) == 1


@pytest.mark.parametrize("adcs_files, words", [
    (["timing.yaml", "spacecraft.yaml", "adcs.yaml"], "is spacecraft.yaml's rigid bus, not the flexible 'calibrated'"),
    (["timing.yaml", "spacecraft.yaml", "adcs_inertia_predictive.yaml", "adcs.yaml"],
     "spacecraft.model_set = 'predictive' (its adcs_inertia_*.yaml) but the plant runs the 'calibrated' vehicle"),
])
def test_the_flight_softwares_inertia_is_the_vehicle_that_runs(tmp_path, adcs_files, words):
    """The feed-forward's inertia comes from the set the plant runs (adcs_inertia_<set>.yaml,
    written with it): another is refused before anything runs, naming the file to give; a
    knowledge error on purpose says so (model_set: assumed) and runs."""
    from marsis_sim.launch import Scenario
    from marsis_sim.params import ParameterError
    d = yaml.safe_load((ROOT / "ros_ws/scenarios/paper_closed_loop_flex_2pct.yaml").read_text())
    d["params_dir"] = str(CONFIG)
    d["nodes"]["adcs"]["params"] = adcs_files
    f = tmp_path / "mine.yaml"
    f.write_text(yaml.safe_dump(d))
    with pytest.raises(ParameterError, match=re.escape(words)):
        Scenario.load(f, tmp_path / "bags")
    d["nodes"]["adcs"]["overrides"] = {"spacecraft": {"model_set": "assumed",
                                                      "inertia_kgm2": [1200.0, 0, 0, 0, 1700.0, 0, 0, 0, 1900.0]}}
    d["nodes"]["adcs"]["params"] = ["timing.yaml", "spacecraft.yaml", "adcs_inertia_calibrated.yaml", "adcs.yaml"]
    f.write_text(yaml.safe_dump(d))
    sc = Scenario.load(f, tmp_path / "bags")
    assert sc.merged["adcs"]["spacecraft"]["inertia_kgm2"][0] == 1200.0
