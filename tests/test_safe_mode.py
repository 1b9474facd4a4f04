"""Safe mode from a tumble (safe_mode_tumble): the flight software, commanded to safe mode,
damps a 1.6 deg/s tumble and turns +X onto the Sun with the thrusters on the gyros and the
coarse sun sensors; it refuses to leave before the Sun is acquired; then it slews back to nadir
on the wheels. In process over the whole run, and through ROS (the same numbers) over its
first part."""
from __future__ import annotations

import numpy as np
import pytest

def scenario(tmp_path, **change):
    from helpers.inprocess import shipped_scenario
    return shipped_scenario("safe_mode_tumble", tmp_path / "bags", **change)


def in_process(sc):
    """The scenario in process, with each step's mode, Sun angle and body rate."""
    from helpers.inprocess import run_scenario_in_process
    trace = []

    def note(fsw, out):
        s = fsw.software
        trace.append((s.mode, s.safe.angle_rad, float(np.linalg.norm(out.omega_body_mci_rad_s))))
    tr, fsw = run_scenario_in_process(sc, note)
    return tr, fsw, trace


def test_safe_mode_acquires_the_sun_from_a_tumble_and_the_way_back_to_nadir(tmp_path, installed_kernel):
    """From 1.6 deg/s: the Sun acquired within 300 s (measured 191.9 s: within 2 deg of +X, the
    rates under 0.03 deg/s, for 30 s), on the thrusters alone (the wheels commanded nothing, so
    their momentum is unchanged but for the bus's rate), with under 0.1 kg of propellant
    (measured 0.045); set_mode nadir is refused before the acquisition, with the reason, and
    accepted after it; the slew back ends on nadir, held to 5 arcsec at the end."""
    from marsis_sim.analysis.metrics import ARCSEC_RAD
    tr, fsw, trace = in_process(scenario(tmp_path))
    ev = [(e["t_s"], e["code"]) for e in tr.events]
    assert [c for _, c in ev] == ["mode_change", "telecommand_refused", "sun_acquired", "mode_change", "mode_change"]
    assert tr.events[1]["text"] == ("set_mode nadir: refused in mode safe: the Sun is not acquired yet "
                                    "(set_mode nadir once it is)")
    t_acq = ev[2][0]
    assert t_acq < 300.0, t_acq
    k = int(round(t_acq / 0.1))
    assert trace[k][0] == "safe" and trace[k][1] < np.radians(2.0) and trace[k][2] < 5e-4
    assert np.degrees(trace[5][2]) > 1.5                                  # it was tumbling
    safe = [i for i, (m, _, _) in enumerate(trace) if m == "safe"]
    h = tr.wheel_momentum_nms[safe[0]:safe[-1]]
    assert np.ptp(h, axis=0).max() < 0.2 * 1.6 * np.pi / 180 * 10          # the bus's rate through Js a.w alone
    assert 0.0 < tr.propellant_kg < 0.1 and fsw.software.propellant_kg == pytest.approx(tr.propellant_kg, rel=1e-12)
    assert tr.events[-1]["text"].startswith("mode slew -> nadir") and fsw.software.mode == "nadir"
    assert np.abs(tr.euler_rad[-1]).max() < 5.0 * ARCSEC_RAD


@pytest.mark.integration
def test_through_ros_the_same_safe_mode(tmp_path, installed_kernel):
    """The first 100 s through the nodes (safe mode entered, the tumble damped, the refusal at
    60 s, the turn onto the Sun under way): the same events and, bit for bit, the same
    attitudes, wheel momenta and thruster pulses."""
    from marsis_sim.bag.reader import decoded
    from marsis_sim.launch import run_scenario
    sc = scenario(tmp_path, duration_s=100.0, telecommands=[{"at_s": 1.0, "command": "set_mode", "mode": "safe"},
                                                            {"at_s": 60.0, "command": "set_mode", "mode": "nadir"}])
    res = run_scenario(sc, quiet=True)
    assert res.code == 0, res.message
    m = decoded(res.bag_dir, topics=["/marsis/attitude", "/marsis/wheels", "/marsis/events", "/marsis/thrusters"])
    tr, _, _ = in_process(sc)
    np.testing.assert_array_equal([[a.roll_rad, a.pitch_rad, a.yaw_rad] for a in m["/marsis/attitude"]], tr.euler_rad)
    np.testing.assert_array_equal([list(w.momentum_nms) for w in m["/marsis/wheels"]], tr.wheel_momentum_nms)
    np.testing.assert_array_equal([list(t.on_time_s) for t in m["/marsis/thrusters"][1:]], tr.thruster_on_s)
    assert [(e.step, e.code) for e in m["/marsis/events"] if e.source == "adcs"] == [
        (e["step"], e["code"]) for e in tr.events]
