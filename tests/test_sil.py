"""The SIL harness (issue #9): the shipped ADCS and the template controller pass the paper's
closed-loop requirements through the pytest fixture and through `marsis sil`; broken, crashing
and silent controllers are told apart, and the bag is kept in every case."""
from __future__ import annotations

import json
import sys

import pytest
import yaml

from conftest import ROOT, SCENARIOS, marsis_cli

pytestmark = pytest.mark.integration
TEMPLATE = f"{sys.executable} {ROOT / 'examples/pd_controller/pd_controller.py'}"
QUITTER = f"{sys.executable} {ROOT / 'tests/helpers/quitting_controller.py'}"


def gains_file(tmp_path, kp_scale=1.0, kd_scale=1.0):
    g = yaml.safe_load((ROOT / "examples/pd_controller/gains.yaml").read_text())
    f = tmp_path / f"gains_{kp_scale}_{kd_scale}.yaml"
    f.write_text(yaml.safe_dump({"kp_nm_per_rad": [kp_scale * x for x in g["kp_nm_per_rad"]],
                                 "kd_nms_per_rad": [kd_scale * x for x in g["kd_nms_per_rad"]]}))
    return f


def short_scenario(tmp_path, duration_s=20.0, input_timeout_s=3.0):
    d = yaml.safe_load((SCENARIOS / "paper_closed_loop_flex_2pct.yaml").read_text())
    d.update(name="short", duration_s=duration_s, params_dir=str(ROOT / "ros_ws/config"))
    d["nodes"]["plant"]["overrides"] = {"loop": {"input_timeout_s": input_timeout_s}}
    f = tmp_path / "short.yaml"
    f.write_text(yaml.safe_dump(d))
    return f


@pytest.mark.parametrize("controller", [None, TEMPLATE], ids=["shipped_adcs", "template"])
def test_passes_the_paper_requirements_through_the_fixture(marsis_sil, controller):
    r = marsis_sil(controller)
    assert r.passed, r.table()
    names = [v.requirement for v in r.verdicts]
    assert "peak pointing error, pitch" in names and "settling of pitch into +/-0.002 deg about zero" in names
    assert len(names) == 11 and all(v.passed for v in r.verdicts) and "run completed as planned" in names
    assert 0.09 < r.metrics["axes"]["pitch"]["peak_error_deg"] < 0.11
    assert (r.bag_dir / "metadata.yaml").is_file()


@pytest.mark.parametrize("controller", [None, TEMPLATE], ids=["shipped_adcs", "template"])
def test_passes_through_marsis_sil(tmp_path, controller):
    args = ["sil", "--out", str(tmp_path), "--quiet", "--json", str(tmp_path / "v.json")]
    r = marsis_cli(*args, *(["--controller", controller] if controller else []), timeout=300)
    assert r.returncode == 0, r.stdout + r.stderr
    assert r.stdout.startswith("MARSIS SIL verdict: PASS") and r.stdout.count("  PASS  ") == 11
    v = json.loads((tmp_path / "v.json").read_text())
    assert v["code"] == 0 and len(v["verdicts"]) == 11 and v["run"] == "completed: 1000 of 1000 steps (100 of 100 s)"


@pytest.mark.parametrize("kp, kd, failing, shown", [
    (1.0, -1.0, "peak pointing error, pitch", "limit 0.2 deg"),           # derivative sign flipped
    (10.0, 10.0, "damping of the pitch oscillation", "limit 0.1"),        # ten times the gains
])
def test_a_broken_controller_fails_naming_requirement_value_and_limit(tmp_path, kp, kd, failing, shown):
    ctrl = f"{TEMPLATE} --gains {gains_file(tmp_path, kp, kd)}"
    r = marsis_cli("sil", "--controller", ctrl, "--out", str(tmp_path), "--quiet", timeout=300)
    assert r.returncode == 1, r.stdout + r.stderr
    line = next(ln for ln in r.stdout.splitlines() if failing in ln)
    assert line.strip().startswith("FAIL") and "measured" in line and shown in line, line


@pytest.mark.parametrize("then, code, words", [("exit", 3, "the controller crashed"),
                                               ("hang", 4, "the controller stopped answering")])
def test_crashing_and_silent_controllers_are_told_apart(tmp_path, marsis_sil, then, code, words):
    r = marsis_sil(f"{QUITTER} --after 30 --then {then}", scenario=short_scenario(tmp_path))
    assert r.code == code, r.table()
    assert words in r.table() and (r.bag_dir / "metadata.yaml").is_file()          # the bag is kept
    if then == "hang":
        assert "no message on /marsis/wheel_cmd for step 30" in r.message
    else:
        assert "exited with status 7" in r.message


def test_bad_requirements_fail_before_anything_starts(tmp_path):
    f = tmp_path / "req.yaml"
    f.write_text("requirements:\n  max_pointing_error_deg: {pitch: 0.2}\n  setling: {axis: pitch}\n")
    r = marsis_cli("sil", "--requirements", str(f), "--out", str(tmp_path / "out"))
    assert r.returncode == 2 and r.stderr.count("\n") == 1, r.stderr
    assert "req.yaml:3: unknown key 'requirements.setling': did you mean 'requirements.settling'?" in r.stderr
    assert not (tmp_path / "out").exists() or not any((tmp_path / "out").glob("*/metadata.yaml"))


def test_real_time_requirements_are_judged_in_a_real_time_run(tmp_path, marsis_sil):
    """In real time the verdict adds the command latency (p99) and the missed steps."""
    d = yaml.safe_load(short_scenario(tmp_path, duration_s=3.0).read_text())
    d.update(mode="realtime", name="rt")
    f = tmp_path / "rt.yaml"
    f.write_text(yaml.safe_dump(d))
    req = tmp_path / "rt_req.yaml"
    req.write_text("requirements:\n  max_pointing_error_deg: {pitch: 0.2}\n"
                   "  realtime: {max_command_latency_s: 0.05, max_missed_steps: 30}\n")
    r = marsis_sil(None, scenario=f, requirements=req)
    names = {v.requirement: v for v in r.verdicts}
    assert "command latency, p99" in names and "missed steps" in names, r.table()
    lat = names["command latency, p99"]
    assert lat.measured is not None and 0 < lat.measured < 0.1, r.table()
    assert r.metrics["realtime"]["late_commands"] is not None


def test_a_controller_command_that_does_not_exist_fails_before_anything_starts(tmp_path):
    r = marsis_cli("sil", "--controller", "no_such_controller_exe --fast", "--out", str(tmp_path / "out"))
    assert r.returncode == 2 and r.stderr.count("\n") == 1, r.stderr
    assert "'nodes.controller.command': executable 'no_such_controller_exe' not found" in r.stderr
    assert not any((tmp_path / "out").glob("paper_*"))


def test_a_run_that_ends_before_the_disturbance_passes_nothing_that_needs_it(tmp_path):
    """The paper's doublet acts 10-22 s; a 20 s run of it: every requirement on the response is
    "not evaluable" and fails (was: settling "0 s PASS" and a PASS verdict), exit 1."""
    r = marsis_cli("sil", "--scenario", str(short_scenario(tmp_path, duration_s=20.0)), "--out", str(tmp_path),
                   "--quiet", "--json", str(tmp_path / "v.json"), timeout=300)
    assert r.returncode == 1, r.stdout + r.stderr
    why = "the run ended at 20 s, before the disturbance ended at 22 s"
    judged = [ln for ln in r.stdout.splitlines() if ln.startswith("  FAIL") or ln.startswith("  PASS")]
    response = [ln for ln in judged if "run completed" not in ln and "commands valid" not in ln]
    assert len(response) == 9 and all(ln.startswith("  FAIL") and why in ln and "not evaluable" in ln
                                      for ln in response), r.stdout
    v = json.loads((tmp_path / "v.json").read_text())
    assert v["code"] == 1 and v["not_evaluable"]["axes.pitch.settling_band_s"] == why
    assert v["run"] == "completed: 200 of 200 steps (20 of 20 s)"


def test_a_controller_that_sends_nan_at_step_0_gets_its_verdict_not_a_traceback(tmp_path):
    """Was: IndexError in the analysis of the one-step bag."""
    r = marsis_cli("sil", "--controller", f"{QUITTER} --after 0 --then nan", "--scenario",
                   str(short_scenario(tmp_path)), "--out", str(tmp_path), "--quiet", timeout=300)
    assert r.returncode == 1 and "Traceback" not in r.stdout + r.stderr, r.stdout + r.stderr
    line = next(ln for ln in r.stdout.splitlines() if "commands valid" in ln)
    assert line.startswith("  FAIL") and "step 0: motor_torque_nm is not finite: [0.0, nan, 0.0]" in line
    run = next(ln for ln in r.stdout.splitlines() if ln.startswith("  run: "))
    assert run.startswith("  run: node failed: node 'plant' exited with status 4"), run
    assert "0 of 200 steps" in run


@pytest.mark.parametrize("signum", [2, 15])
def test_marsis_sil_interrupted_exits_128_plus_the_signal(tmp_path, signum):
    import signal
    import subprocess
    import time
    p = subprocess.Popen([str(ROOT / ".venv/bin/marsis"), "sil", "--scenario",
                          str(short_scenario(tmp_path, duration_s=600.0)), "--out", str(tmp_path)],
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    for line in p.stdout:
        if "ROS_DOMAIN_ID=" in line:
            break
    time.sleep(1.0)
    p.send_signal(signum)
    out = p.communicate(timeout=60)[0]
    assert p.returncode == 128 + signum, out
    name = signal.Signals(signum).name
    assert f"MARSIS SIL verdict: ERROR: interrupted (interrupted by {name})" in out
    assert "run: interrupted: interrupted by " + name in out


def test_a_controller_on_the_flown_sensors_takes_the_on_board_estimate(tmp_path):
    """``marsis sil --scenario flown_closed_loop_flex_2pct`` with the template on ``--attitude
    estimate``: the flight software runs as the navigation alone (its estimate published, no
    command: its status says so), the template commands nothing until the estimate is valid
    and then its PD law on the estimate, bit for bit (recomputed from the bag); the run
    passes the paper's requirements. Two commanders are refused before anything starts."""
    import numpy as np
    sys.path.insert(0, str(ROOT / "examples" / "pd_controller"))
    import pd_law
    from marsis_sim.bag.reader import decoded
    r = marsis_cli("sil", "--scenario", "flown_closed_loop_flex_2pct", "--out", str(tmp_path), "--quiet",
                   "--controller", f"{TEMPLATE} --attitude estimate", timeout=300)
    assert r.returncode == 0 and r.stdout.startswith("MARSIS SIL verdict: PASS"), r.stdout + r.stderr
    bag = tmp_path / "flown_closed_loop_flex_2pct"
    m = decoded(bag, topics=["/marsis/adcs/estimate", "/marsis/wheel_cmd", "/marsis/orbit", "/marsis/wheels",
                             "/marsis/adcs/status"])
    est, cmd, orb = m["/marsis/adcs/estimate"], m["/marsis/wheel_cmd"], m["/marsis/orbit"]
    assert len(cmd) == len(est) == 1000 or len(cmd) == len(est) == 1001
    assert all(s.detail == "navigation only (navigation.commands: false)" for s in m["/marsis/adcs/status"])
    g = pd_law.load_gains()
    kp, kd = np.asarray(g["kp_nm_per_rad"], float), np.asarray(g["kd_nms_per_rad"], float)
    pinv = pd_law.axes_pinv([[a.x, a.y, a.z] for a in m["/marsis/wheels"][0].axis_body])
    first = next(k for k, e in enumerate(est) if e.valid)
    assert 5 <= first <= 10                                   # the first tracker solution, delivered
    for k, (e, c) in enumerate(zip(est, cmd)):
        assert c.step == e.step == k
        if not e.valid:
            assert list(c.motor_torque_nm) == [0.0, 0.0, 0.0]
            continue
        q = [e.q_lvlh_to_body_est.x, e.q_lvlh_to_body_est.y, e.q_lvlh_to_body_est.z, e.q_lvlh_to_body_est.w]
        o = e.omega_body_mci_rad_s_est
        u = pd_law.motor_torques(q, pd_law.body_rate_lvlh([o.x, o.y, o.z], q, orb[k].lvlh_rate_rad_s), kp, kd, pinv)
        assert list(c.motor_torque_nm) == [float(x) for x in u], k
    # the flight software commanding beside a controller: refused, one line
    d = yaml.safe_load((SCENARIOS / "flown_closed_loop_flex_2pct.yaml").read_text())
    d["nodes"]["controller"] = {"command": TEMPLATE.split()}
    d["params_dir"] = str(ROOT / "ros_ws/config")
    f = tmp_path / "two.yaml"
    f.write_text(yaml.safe_dump(d))
    r = marsis_cli("launch", str(f), "--out", str(tmp_path / "two"), timeout=60)
    assert r.returncode == 2 and "would both command the wheels" in r.stderr and not (tmp_path / "two").exists()
    # the navigation alone on the ideal sensors: nothing to estimate
    d = yaml.safe_load((SCENARIOS / "paper_closed_loop_flex_2pct.yaml").read_text())
    d["nodes"]["adcs"]["overrides"] = {"navigation": {"commands": False}}
    d["nodes"]["controller"] = {"command": TEMPLATE.split()}
    d["params_dir"] = str(ROOT / "ros_ws/config")
    f.write_text(yaml.safe_dump(d))
    r = marsis_cli("launch", str(f), "--out", str(tmp_path / "two"), timeout=60)
    assert r.returncode == 2 and "needs 'sensors: flown'" in r.stderr and not (tmp_path / "two").exists()
