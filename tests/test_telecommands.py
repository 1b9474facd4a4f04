"""Telecommands by hand to a running simulation: `marsis tc` finds the run's domain, the flight
software answers each at once (accepted, or refused with its reason, the run going on), a bad
one is one line before anything is sent; the Slew action gives feedback each step and its
result at the slew's end; every accepted one is an event in the bag."""
from __future__ import annotations

import json
import subprocess
import sys
import time

import pytest
import yaml

from conftest import CONFIG, ROOT

pytestmark = pytest.mark.integration


def tc(*args):
    return subprocess.run([sys.executable, "-m", "marsis_sim.cli", "tc", *args], capture_output=True, text=True,
                          timeout=60)


def test_telecommands_by_hand_to_a_running_simulation(tmp_path):
    from marsis_sim.bag.reader import decoded
    from marsis_sim.launch.domain import live_runs
    d = yaml.safe_load((ROOT / "ros_ws/scenarios/slew_and_back.yaml").read_text())
    name = f"tc_by_hand_{tmp_path.name}"[:60]
    d.update(name=name, params_dir=str(CONFIG), duration_s=700.0, out_dir=str(tmp_path / "bags"))
    d.pop("telecommands")
    f = tmp_path / "run.yaml"
    f.write_text(yaml.safe_dump(d))
    run = subprocess.Popen([sys.executable, "-m", "marsis_sim.cli", "launch", str(f), "--quiet"],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        t0 = time.monotonic()
        while not any(r.get("scenario") == name for r in live_runs()) and time.monotonic() - t0 < 30:
            time.sleep(0.05)
        bad = tc("set_mode", "sport", "--run", name)                   # checked here, never sent
        assert bad.returncode == 2 and bad.stdout == "" and len(bad.stderr.strip().splitlines()) == 1
        assert "telecommand.mode = 'sport': allowed nadir, inertial, safe" in bad.stderr
        rot = tc("slew", "0", "0", "1", "1", "--run", name)
        assert rot.returncode == 2 and "not a rotation" in rot.stderr
        slew = subprocess.run([sys.executable, str(ROOT / "tests/helpers/slew_client.py"), "5.0"], capture_output=True,
                              text=True, timeout=90,
                              env={**__import__("os").environ,
                                   "ROS_DOMAIN_ID": str(next(r["domain_id"] for r in live_runs()
                                                             if r.get("scenario") == name))})
        res = json.loads(slew.stdout.strip().splitlines()[-1])
        assert res["accepted"] and res["reached"], res
        # feedback every step, counting down (the last few may cross the result on the wire)
        assert res["feedback"] > 100 and res["first_time_to_go_s"] > 100.0 > 2.0 > res["least_time_to_go_s"]
        assert res["final_error_rad"] < 1e-3
        refused = tc("unload", "--run", name)                          # inertial allows it; no thrusters here
        assert refused.returncode == 1 and "refused" in refused.stderr and "no thrusters" in refused.stderr
        back = tc("set_mode", "nadir", "--run", name)
        assert back.returncode == 0 and back.stdout.startswith("accepted (run "), back.stderr
        out, err = run.communicate(timeout=120)
    finally:
        if run.poll() is None:
            run.kill()
    assert run.returncode == 0, err
    bag = next((tmp_path / "bags").iterdir())
    ev = [(e.code, e.text) for e in decoded(bag, topics=["/marsis/events"])["/marsis/events"]]
    codes = [c for c, _ in ev]
    assert codes[:3] == ["mode_change", "mode_change", "mode_change"], ev        # slew, -> inertial, -> slew (nadir)
    assert ev[0][1].startswith("mode nadir -> slew (slew to") and "set_mode nadir" in ev[2][1]


def test_no_run_to_talk_to_and_a_typo_are_one_line():
    r = tc("unload", "--run", "no_such_run_here")
    assert r.returncode == 2 and "--run no_such_run_here: no run of that name" in r.stderr
    r = tc("set_mod", "nadir")
    assert r.returncode == 2 and r.stderr.strip() == ("marsis: error: telecommand 'set_mod': did you mean 'set_mode'? "
                                                      "allowed set_mode, slew, unload, fdir")
