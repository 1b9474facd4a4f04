"""The flight software's modes (marsis_adcs.modes, .guidance, .safe_mode): the slew profile
against its closed form, the mode table's refusals, the telecommands' validation, and the
timeline's order."""
from __future__ import annotations

import math

import yaml

import numpy as np
import pytest

from conftest import CONFIG, ROOT


def params(**over):
    from marsis_adcs.config import load_params_files
    p = load_params_files([CONFIG / f for f in ("timing.yaml", "spacecraft.yaml", "adcs_inertia_calibrated.yaml",
                                                "adcs.yaml", "modes.yaml")])
    p.update(over)
    return p


def test_an_eigenaxis_slew_follows_its_trapezoid_and_ends_on_the_target():
    """A 30 deg slew about a skew axis at 0.002 rad/s and 5e-5 rad/s^2: 40 s to the rate, the
    rate held, 40 s down: (0.5236 - 0.08) / 0.002 + 80 = 301.8 s. The commanded attitude turns
    about one fixed axis, its angle from the start is the profile's (the integral of the rate,
    by the trapezoid rule, within 1e-12), and the end is the target to round-off."""
    from marsis_adcs.attitude import eigenaxis_error
    from marsis_adcs.guidance import Slew, SlewLimits
    lim = SlewLimits(0.002, 5e-5)
    q0 = (0.1, -0.2, 0.3, math.sqrt(1 - 0.14))
    ax = np.array([1.0, 2.0, -2.0]) / 3.0
    th = math.radians(30.0)
    from marsis_adcs.attitude import quat_product
    q1 = quat_product(q0, (*(ax * math.sin(th / 2)), math.cos(th / 2)))
    s = Slew.plan(100.0, q0, q1, lim)
    np.testing.assert_allclose(s.axis, ax, atol=1e-12)
    assert s.angle_rad == pytest.approx(th, rel=1e-12)
    assert s.duration_s == pytest.approx((th - 0.08) / 0.002 + 80.0, rel=1e-12)
    ts = np.linspace(100.0, 100.0 + s.duration_s, 3019)
    prof = np.array([s.profile(t) for t in ts])
    assert prof[:, 1].max() == pytest.approx(0.002) and np.abs(prof[:, 2]).max() == pytest.approx(5e-5)
    integral = np.concatenate([[0.0], np.cumsum(0.5 * (prof[1:, 1] + prof[:-1, 1]) * np.diff(ts))])
    np.testing.assert_allclose(prof[:, 0], integral, atol=2e-6)         # the trapezoid rule's own error
    for t in (150.0, 250.0, 380.0):
        q, w, _ = s.command(t)
        e, a = eigenaxis_error(q0, q)
        assert a == pytest.approx(s.profile(t)[0], abs=1e-12)
        np.testing.assert_allclose(np.array(e) / a, ax, atol=1e-9)
        np.testing.assert_allclose(w, ax * s.profile(t)[1], atol=1e-15)
    q_end, w_end, _ = s.command(100.0 + s.duration_s + 1.0)
    assert eigenaxis_error(q_end, q1)[1] < 1e-12 and w_end == (0.0, 0.0, 0.0)
    short = Slew.plan(0.0, q0, quat_product(q0, (*(ax * math.sin(0.01)), math.cos(0.01))), lim)
    assert short.duration_s == pytest.approx(2 * math.sqrt(0.02 / 5e-5), rel=1e-12)   # a triangle


def test_the_mode_table_refuses_with_the_reason_and_changes_nothing():
    from marsis_adcs.modes import ModeManager, Telecommand
    m = ModeManager(params(), can_safe="", can_unload="no thrusters (thrusters.yaml)")
    slew = Telecommand.from_dict({"command": "slew", "target_q_mci_to_body": [0, 0, 0, 1]})
    assert m.submit(slew).accepted and m.queue == [slew]
    again = m.submit(Telecommand.from_dict({"command": "set_mode", "mode": "inertial"}))
    assert not again.accepted and "already waiting" in again.reason
    m.queue.clear()
    m.state.mode = "slew"
    r = m.submit(Telecommand.from_dict({"command": "unload"}))
    assert not r.accepted and r.reason.startswith("refused in mode slew: it accepts fdir, set_mode:safe")
    assert r.mode == "slew" and m.queue == []
    m.state.mode = "safe"
    r = m.submit(Telecommand.from_dict({"command": "set_mode", "mode": "nadir"}))
    assert not r.accepted and "the Sun is not acquired yet" in r.reason
    m.state.sun_acquired = True
    assert m.submit(Telecommand.from_dict({"command": "set_mode", "mode": "nadir"})).accepted
    m.queue.clear()
    m.state.mode = "nadir"
    r = m.submit(Telecommand.from_dict({"command": "unload"}))
    assert not r.accepted and r.reason == "refused: no thrusters (thrusters.yaml)"


@pytest.mark.parametrize("d, msg", [
    ({"command": "warp"}, r"telecommand.command = 'warp': allowed set_mode, slew, unload, fdir"),
    ({"command": "set_mode", "mode": "sport"}, r"telecommand.mode = 'sport': allowed nadir, inertial, safe"),
    ({"command": "slew", "target_q_mci_to_body": [0, 0, 1, 1]}, r"norm 1.41421, not a rotation"),
    ({"command": "slew", "target_q_mci_to_body": [0, 0, 1]}, r"allowed four numbers x, y, z, w of norm 1"),
    ({"command": "slew"}, r"telecommand.target_q_mci_to_body: required by command slew"),
    ({"command": "unload", "mode": "nadir"}, r"unknown key 'mode' for command unload"),
    ({"command": "fdir", "function": "wheels", "enable": "no"}, r"telecommand.enable = 'no': allowed true, false"),
])
def test_a_bad_telecommand_is_named(d, msg):
    from marsis_adcs.config import ConfigError
    from marsis_adcs.modes import Telecommand
    with pytest.raises(ConfigError, match=msg):
        Telecommand.from_dict(d, "telecommand")


def test_the_timeline_runs_in_order_and_refuses_disorder_and_the_runs_end():
    from marsis_adcs.config import ConfigError
    from marsis_adcs.modes import ModeManager, timeline
    tl = {"tc_000": {"at_s": 5.0, "command": "set_mode", "mode": "inertial"},
          "tc_001": {"at_s": 5.0, "command": "unload"}, "tc_002": {"at_s": 9.0, "command": "set_mode", "mode": "nadir"}}
    m = ModeManager(params(timeline=tl))
    assert [tc.command for tc in m.due(4.9)] == [] and [tc.command for tc in m.due(5.0)] == ["set_mode", "unload"]
    assert m.due(8.0) == [] and [tc.mode for tc in m.due(9.05)] == ["nadir"] and m.due(100.0) == []
    with pytest.raises(ConfigError, match=r"'timeline.tc_001.at_s' = 3: before the command before it \(5 s\)"):
        timeline({"timeline": {**tl, "tc_001": {"at_s": 3.0, "command": "unload"}}})
    with pytest.raises(ConfigError, match=r"'timeline.tc_002.at_s' = 9: beyond the run's 8 s"):
        timeline({"timeline": tl}, 8.0)


def test_safe_mode_turns_the_axis_onto_the_sun_and_damps_the_rates():
    """The law alone on a rigid body (J = diag 1400): from a 1 deg/s tumble with the Sun 120 deg
    off the axis, torque-limited, it ends with the Sun within the acquisition angle, the rates
    below their bound, acquired (a closed-form rigid body, Euler's equations stepped at 0.1 s)."""
    from marsis_adcs.safe_mode import SafeParams, SunAcquisition
    sp = SafeParams.from_dict(params())
    law = SunAcquisition(sp, 0.1)
    J = np.diag([1400.0, 1300.0, 1450.0])
    w = np.radians([0.6, -0.5, 0.6])
    sun_i = np.array([-0.5, math.sqrt(3) / 2, 0.0])          # 120 deg from +X at the start
    R = np.eye(3)                                            # body to inertial
    peak = 0.0
    for _ in range(6000):
        tau = law.torque(w, R.T @ sun_i)
        peak = max(peak, float(np.linalg.norm(tau)))
        for _sub in range(10):
            wd = np.linalg.solve(J, tau - np.cross(w, J @ w))
            w = w + wd * 0.01
            wx = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
            R = R @ (np.eye(3) + wx * 0.01 + wx @ wx * 5e-5)
            u, _, vt = np.linalg.svd(R)
            R = u @ vt
    ang = math.degrees(math.acos(np.clip(sp.sun_axis_body @ (R.T @ sun_i), -1, 1)))
    assert law.acquired and ang < math.degrees(sp.acquired_rad) and np.linalg.norm(w) < sp.acquired_rad_s
    assert peak == pytest.approx(sp.max_torque_nm)


SLEW = ROOT / "ros_ws/scenarios/slew_and_back.yaml"


def slew_scenario(tmp_path, **change):
    from helpers.inprocess import shipped_scenario
    return shipped_scenario("slew_and_back", tmp_path / "bags", **change)


def slew_in_process(sc):
    """The scenario in process, with each step's mode and the law's attitude error."""
    from helpers.inprocess import run_scenario_in_process
    errors = []
    tr, fsw = run_scenario_in_process(sc, lambda f, out: errors.append(
        (f.software.mode, f.last.law.attitude_error_angle_rad if f.last else 0.0)))
    return tr, fsw, errors


def test_the_timeline_slews_out_and_back_with_every_transition_an_event(tmp_path, installed_kernel):
    """slew_and_back in process: nadir -> the nadir attitude brought to rest (10 s; the orbit
    rate 1.22e-3 rad/s at 5e-5 rad/s^2: 24.3 s) -> inertial -> a 20 deg slew (40 s: 214.5 s at
    modes.yaml's limits) -> the off-loading refused in the slew (60 s) -> inertial -> back to
    nadir (300 s: a slew and the spin-up to the orbit rate) -> nadir. The commanded motion is
    continuous, so the attitude follows it to 0.01 deg through every segment (measured 0.0064)
    and holds the inertial target to 0.002 deg; nadir (the LVLH frame predicted by Kepler's
    equation 533 s ahead) is reached to 0.005 deg (measured 18 arcsec from LVLH), within 20
    arcsec after it and under one at the end; the wheels stay under 6 of their 10 N m s."""
    from marsis_sim.analysis.metrics import ARCSEC_RAD
    sc = slew_scenario(tmp_path)
    tr, fsw, errors = slew_in_process(sc)
    ev = [(e["step"], e["code"]) for e in tr.events]
    assert ev == [(100, "mode_change"), (344, "mode_change"), (400, "mode_change"), (600, "telecommand_refused"),
                  (2546, "mode_change"), (3000, "mode_change"), (8333, "mode_change")]
    texts = [e["text"] for e in tr.events]
    assert texts[0].startswith("mode nadir -> slew (set_mode inertial): the nadir attitude brought to rest in 24.3 s")
    assert texts[2].startswith("mode inertial -> slew (slew to") and "a slew of 20.001 deg, 214.5 s" in texts[2]
    assert texts[3] == "unload: refused in mode slew: it accepts fdir, set_mode:safe"
    assert texts[6].startswith("mode slew -> nadir: the slew ended")
    slewing = [a for m, a in errors if m == "slew"]
    assert len(slewing) > 7000 and max(slewing) < np.radians(0.01), np.degrees(max(slewing))
    assert max(a for m, a in errors if m == "inertial") < np.radians(0.002)
    assert errors[8333][1] < np.radians(0.005) and fsw.software.mode == "nadir"
    assert np.abs(tr.euler_rad[8333:]).max() < 20.0 * ARCSEC_RAD and np.abs(tr.euler_rad[-1]).max() < ARCSEC_RAD
    assert np.abs(tr.wheel_momentum_nms).max() < 6.0
    assert np.abs(tr.euler_rad[:100]).max() < 1.0 * ARCSEC_RAD          # nadir held before the first command


@pytest.mark.parametrize("tcs, msg", [
    ([{"at_s": 10.0, "command": "warp"}], r"telecommands\[0\].command = 'warp': allowed set_mode, slew"),
    ([{"at_s": 10.0, "command": "slew", "target_q_mci_to_body": [0, 0, 1, 1]}], r"telecommands\[0\].target_q_mci_to_body"
                                                                                 r" = \[0.0, 0.0, 1.0, 1.0\]: norm 1.41421"),
    ([{"at_s": 10.0, "command": "unload"}, {"at_s": 5.0, "command": "unload"}],
     r"telecommands\[1\].at_s' = 5: before the command before it"),
    ([{"at_s": 950.0, "command": "unload"}], r"telecommands\[0\].at_s' = 950: beyond the run's 900 s"),
])
def test_a_bad_timeline_is_one_line_exit_2_and_nothing_written(tmp_path, tcs, msg):
    import re
    import subprocess
    import sys
    d = yaml.safe_load(SLEW.read_text())
    d.update(params_dir=str(CONFIG), telecommands=tcs, out_dir=str(tmp_path / "bags"))
    f = tmp_path / "bad.yaml"
    f.write_text(yaml.safe_dump(d))
    r = subprocess.run([sys.executable, "-m", "marsis_sim.cli", "launch", str(f)], capture_output=True, text=True,
                       cwd=tmp_path)
    assert r.returncode == 2 and r.stdout == "" and len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert re.search(msg, r.stderr), r.stderr
    assert not (tmp_path / "bags").exists()


@pytest.mark.integration
def test_through_ros_the_same_modes_and_the_same_numbers(tmp_path, installed_kernel):
    """The timeline's first 320 s through the node (out to the target, and the way back
    begun): the same events at the same steps, its status's modes, its housekeeping at 1 Hz and
    at each change, and every attitude and wheel momentum the in-process run's, bit for bit."""
    from marsis_sim.bag.reader import decoded
    from marsis_sim.launch import run_scenario
    sc = slew_scenario(tmp_path, duration_s=320.0)       # (the way back to nadir: in process)
    res = run_scenario(sc, quiet=True)
    assert res.code == 0, res.message
    m = decoded(res.bag_dir, topics=["/marsis/attitude", "/marsis/wheels", "/marsis/events", "/marsis/adcs/status",
                                     "/marsis/adcs/housekeeping"])
    tr, fsw, _ = slew_in_process(sc)
    np.testing.assert_array_equal([[a.roll_rad, a.pitch_rad, a.yaw_rad] for a in m["/marsis/attitude"]], tr.euler_rad)
    np.testing.assert_array_equal([list(w.momentum_nms) for w in m["/marsis/wheels"]], tr.wheel_momentum_nms)
    assert [(e.step, e.code, e.text) for e in m["/marsis/events"]] == [(e["step"], e["code"], e["text"])
                                                                        for e in tr.events]
    modes = {s.step: s.mode for s in m["/marsis/adcs/status"]}
    assert [modes[k] for k in (50, 200, 380, 1000, 2700, 3100)] == [1, 5, 4, 5, 4, 5]
    hk = m["/marsis/adcs/housekeeping"]
    assert [h.step for h in hk[:3]] == [0, 10, 20] and hk[10].mode == "slew" and hk[40].mode == "inertial"
    assert {h.mode for h in hk} == {"nadir", "inertial", "slew"} and hk[-1].telecommands_refused == 1
    assert hk[-1].telecommands_accepted == 3 and list(hk[-1].wheel_in_use) == [True] * 4


def test_fdir_puts_the_software_in_safe_mode_and_says_why():
    """An estimate too uncertain for too long, and a wheel failure the others cannot absorb,
    each take the software from nadir to safe mode (an event naming the cause); safe mode is
    left only by telecommand, once the Sun is acquired."""
    from marsis_adcs.config import load_params_files
    from marsis_adcs.software import AttitudeSoftware
    p = load_params_files([CONFIG / f for f in ("timing.yaml", "spacecraft.yaml", "wheels_four.yaml", "orbit.yaml",
                                                "adcs_inertia_calibrated.yaml", "adcs.yaml", "thrusters.yaml",
                                                "modes.yaml", "fdir.yaml")])
    p["fdir"]["estimate"].update(max_sigma_rad=1e-4, persistence_s=1.0)
    p["unloading"]["com_bus_m"] = [0.0, 0.0, 0.0]
    sw = AttitudeSoftware(p, 0.1, sun_sensors=True)
    q, w, h = (0.0, 0.0, 0.0, 1.0), (0.0, 0.0, 1e-3), np.zeros(4)
    qml, r, v = (0.0, 0.0, 0.0, 1.0), (3.6e6, 0.0, 0.0), (0.0, 4.0e3, 0.0)
    codes = []
    for k in range(30):
        sigma = 5e-5 if k < 10 else 2e-4                 # above the bound from step 10
        c = sw.step(k, q, w, 1e-3, 0.0, h, qml, [], sigma, r, v)
        codes += [(e.step, e.code, e.text) for e in c.events]
    assert [(s, c) for s, c, _ in codes] == [(20, "fdir_estimate_uncertain"), (20, "mode_change")]
    assert codes[1][2] == "mode nadir -> safe: the attitude estimate is too uncertain" and sw.mode == "safe"
    assert c.thruster_on_time_s is not None and not c.motor_torque_nm.any()          # the wheels idle
    # a second software: wheels 1, 2 and 3 fail one after another; the third leaves two
    sw = AttitudeSoftware(p, 0.1, sun_sensors=True)
    sw.fdir.failed.extend([0, 1])
    from marsis_adcs.fdir import Isolation
    ev = sw._isolated(Isolation(2, 5, (0.0, 0.0, 0.3, 0.0), False)), *sw._to_safe(5, "the wheels cannot hold the attitude")
    assert [e.code for e in ev] == ["fdir_wheel_unrecoverable", "mode_change"] and sw.mode == "safe"
    assert ev[1].text == "mode nadir -> safe: the wheels cannot hold the attitude"


def test_an_off_loading_by_telecommand_at_its_time_and_one_refused():
    """The timeline's unload at 2 s starts the off-loading (an event saying so) when the wheels
    hold more than its stop; with less, the same command is refused with the reason."""
    from marsis_adcs.config import load_params_files
    from marsis_adcs.software import AttitudeSoftware
    files = ("timing.yaml", "spacecraft.yaml", "wheels_four.yaml", "orbit.yaml", "adcs_inertia_calibrated.yaml",
             "adcs.yaml", "thrusters.yaml", "modes.yaml")
    for h_each, expect in ((1.0, "unloading_started"), (0.1, "telecommand_refused")):
        p = load_params_files([CONFIG / f for f in files])
        p["unloading"]["com_bus_m"] = [0.0, 0.0, 0.0]
        p["timeline"] = {"tc_000": {"at_s": 2.0, "command": "unload"}}
        sw = AttitudeSoftware(p, 0.1)
        h = np.array([h_each, -h_each, h_each, h_each])                 # |A h| = 2 h_each / sqrt(3) ... > stop
        got = []
        for k in range(25):
            c = sw.step(k, (0.0, 0.0, 0.0, 1.0), (0.0, 0.0, 1e-3), 1e-3, 0.0, h, (0.0, 0.0, 0.0, 1.0), [],
                        float("nan"), (3.6e6, 0.0, 0.0), (0.0, 4.0e3, 0.0))
            got += [(e.step, e.code, e.text) for e in c.events]
        assert [(s, code) for s, code, _ in got] == [(20, expect)], got
        if expect == "telecommand_refused":
            assert "is already below the off-loading's stop (1 N m s)" in got[0][2]
        else:
            assert got[0][2] == "wheel off-loading started by telecommand" and sw.unloader.active
