"""Fault injection and the plant's response to bad commands (issue #9): each fault's effect in
the recorded bag, the events the plant and the fault node record, the watchdog."""
from __future__ import annotations

import numpy as np
import pytest

from test_loop_integration import DT, N, launch, scenario

pytestmark = pytest.mark.integration


def run(tmp_path, name, faults=None, loop=None, **top):
    ov = {"plant": {"loop": {"input_timeout_s": 20.0, "start_timeout_s": 60.0, **(loop or {})}}}
    res = launch(scenario(tmp_path, name, overrides=ov, faults=faults, **top), tmp_path)
    from marsis_sim.bag.dataset import open_bag
    return res, open_bag(res.bag_dir)


def events(bag, code=None):
    if "/marsis/events" not in bag:
        return []
    e = bag["/marsis/events"]
    return [(int(k), c, src) for k, c, src in zip(e.step, e["code"], e["source"]) if code is None or c == code]


def applied(bag):
    """The commanded part of the motor torque applied over [t_k, t_k+1), by step k: what the
    wheel state of k+1 reports, less the doublet routed through the (body-axis) wheels."""
    w, d = bag["/marsis/wheels"], bag["/marsis/disturbance"]
    dist = dict(zip(d.step.tolist(), d.vector("torque_body_nm")))
    return {int(k) - 1: row + dist[int(k) - 1] for k, row in zip(w.step, w["applied_torque_nm"]) if k > 0}


def test_delayed_dropped_and_corrupted_commands_reach_the_plant_as_planned(tmp_path):
    faults = {"seed": 4, "command_delay_steps": 3, "command_drop": {"steps": [20, 21]},
              "command_corrupt": {"steps": [60], "value": "nan", "wheel": 2}}
    res, bag = run(tmp_path, "faulty", faults, loop={"invalid_command": "zero"})
    assert res.code == 0, res.message
    ctrl = {int(k): row for k, row in zip(bag["/marsis/wheel_cmd"].step, bag["/marsis/wheel_cmd"]["motor_torque_nm"])}
    plant = bag["/marsis/faults/wheel_cmd"]
    got = dict(zip(plant.step.tolist(), plant["motor_torque_nm"]))
    assert [len(got[k]) for k in range(3)] == [0, 0, 0]                       # nothing yet to delay
    for k in range(3, N):
        if k in (20, 21):
            assert len(got[k]) == 0                                             # dropped
        elif k == 60:
            assert np.isnan(got[k][2]) and got[k][0] == ctrl[57][0]
        else:
            assert list(got[k]) == list(ctrl[k - 3]), k                        # delayed by 3
    codes = events(bag)
    assert (0, "fault_delay", "faults") in codes and (20, "fault_drop", "faults") in codes
    assert (60, "fault_corrupt", "faults") in codes and (60, "invalid_command", "plant") in codes
    u = applied(bag)
    np.testing.assert_array_equal(u[60], [0.0, 0.0, 0.0])                      # policy: zero
    np.testing.assert_array_equal(u[20], u[19])                                # missing: last held
    np.testing.assert_array_equal(u[21], u[19])
    assert bag["/marsis/truth/attitude"].step.tolist() == list(range(N + 1))   # the truth is recorded
    # the same seed and plan give the same run, bit for bit
    res2, bag2 = run(tmp_path, "faulty_again", faults, loop={"invalid_command": "zero"})
    assert bag2.raw("/marsis/truth/attitude")[1] == bag.raw("/marsis/truth/attitude")[1]


def test_watchdog_zeroes_after_missed_commands_and_releases(tmp_path):
    res, bag = run(tmp_path, "wd", {"command_drop": {"steps": list(range(30, 40))}},
                   loop={"watchdog_missed_commands": 4})
    assert res.code == 0, res.message
    u = applied(bag)
    for k in range(30, 33):
        np.testing.assert_array_equal(u[k], u[29])                             # held while < 4 missing
    for k in range(33, 40):
        np.testing.assert_array_equal(u[k], [0.0, 0.0, 0.0])                   # zeroed by the watchdog
    assert np.any(u[40] != 0)
    assert (33, "watchdog_zero", "plant") in events(bag) and (40, "watchdog_recovered", "plant") in events(bag)


@pytest.mark.parametrize("policy", ["hold", "stop"])
def test_invalid_command_policy(tmp_path, policy):
    res, bag = run(tmp_path, f"inv_{policy}", {"command_corrupt": {"steps": [50], "value": "out_of_range"}},
                   loop={"invalid_command": policy})
    if policy == "stop":
        assert res.code == 1 and "plant" in res.message
        assert (50, "invalid_command", "plant") in events(bag)
        assert int(bag["/marsis/truth/attitude"].step.max()) == 50             # stopped at the bad step
    else:
        assert res.code == 0, res.message
        u = applied(bag)
        np.testing.assert_allclose(u[50], u[49], rtol=0, atol=1e-15)
        assert events(bag, "invalid_command") == [(50, "invalid_command", "plant")]


def test_sensor_bias_is_seen_by_the_controller_and_the_truth_recorded_beside(tmp_path):
    """A 2e-4 rad bias about body Z (pitch) on what the flight software sees: it holds the
    sensed pitch at zero, so the truth settles near -2e-4 rad, while the recorded truth and
    the sensed attitude differ by the bias."""
    bias = 2e-4
    res, bag = run(tmp_path, "bias", {"sensor": {"attitude_bias_rad": [0.0, 0.0, bias], "rate_noise_rad_s": 1e-7},
                                     "seed": 3}, duration_s=6.0)
    assert res.code == 0, res.message
    truth, seen = bag["/marsis/truth/attitude"], bag["/marsis/attitude"]
    np.testing.assert_allclose(seen["pitch_rad"] - truth["pitch_rad"], bias, atol=1e-9)
    w_t, w_s = truth["omega_body_mci_rad_s.z"], seen["omega_body_mci_rad_s.z"]
    assert 5e-8 < np.std(w_s - w_t) < 2e-7                                     # the rate noise
    assert abs(truth["pitch_rad"][0]) < 1e-12 and truth["pitch_rad"][-1] < -0.5 * bias   # driven off by the bias


@pytest.mark.parametrize("kind", ["no_torque", "stuck"])
def test_failed_wheel(tmp_path, kind):
    res, bag = run(tmp_path, f"wf_{kind}", {"wheel_failure": {"wheel": "pitch", "from_s": 1.0, "kind": kind}})
    assert res.code == 0, res.message
    w = bag["/marsis/wheels"]
    k_fail = int(round(1.0 / DT))
    assert events(bag, "wheel_failure") == [(k_fail, "wheel_failure", "plant")]
    speed = w["speed_rad_s"][:, 2]
    assert np.abs(speed[k_fail]) > 1e-3                                        # spinning when it fails
    if kind == "no_torque":
        # no motor torque: the wheel's absolute spin momentum J_s (speed + bus rate) is kept
        h_abs = 0.2 * (speed + bag["/marsis/truth/attitude"]["omega_body_mci_rad_s.z"])
        np.testing.assert_allclose(h_abs[k_fail:], h_abs[k_fail], rtol=1e-9)
        assert np.all(w["applied_torque_nm"][k_fail + 1:, 2] == 0.0)
    else:
        assert np.abs(speed[k_fail + 2:]).max() < 1e-2 * np.abs(speed[k_fail])   # seized


def test_bad_faults_fail_pre_flight_with_one_line(tmp_path):
    from conftest import marsis_cli
    for faults, message in (({"command_delay_steps": -1}, "faults.command_delay_steps = -1: allowed an integer"),
                            ({"command_drop": {"probabilty": 0.1}}, "faults.command_drop: unknown key 'probabilty'"),
                            ({"command_corrupt": {"value": "zero"}}, "faults.command_corrupt.value = 'zero'"),
                            ({"wheel_failure": {"wheel": "pitch", "kind": "melted", "from_s": 1}},
                             "faults.wheel_failure")):
        f = scenario(tmp_path, "bad", faults=faults)
        r = marsis_cli("check", str(f))
        assert r.returncode == 2 and r.stderr.count("\n") == 1 and message in r.stderr, r.stderr


def test_realtime_watchdog_zeroes_the_wheels_of_a_silent_controller(tmp_path):
    """Real time: the controller answers steps 0-29, then falls silent; after 3 ticks without a
    fresh command the watchdog zeroes the wheel torques, says so in the bag, and the run goes
    on to its end (in real time nothing waits for the controller)."""
    ov = {"plant": {"loop": {"watchdog_missed_commands": 3, "start_timeout_s": 60.0}}}
    res = launch(scenario(tmp_path, "rt_wd", adcs=False, controller=["--after", "30", "--then", "hang",
                                                                        "--torque", "0.01"],
                          overrides=ov, mode="realtime"), tmp_path)
    assert res.code == 0, res.message
    from marsis_sim.bag.dataset import open_bag
    bag = open_bag(res.bag_dir)
    # (a loaded machine may delay the controller by 3 ticks before it falls silent: each such
    # zeroing is then followed by a recovery at its next command)
    zero = [k for k, c, _ in events(bag, "watchdog_zero")]
    recovered = [k for k, c, _ in events(bag, "watchdog_recovered")]
    assert 31 <= zero[-1] <= 40 and len(recovered) == len(zero) - 1, events(bag)
    assert all(z < r < z_next for z, r, z_next in zip(zero, recovered, zero[1:])), events(bag)
    u = applied(bag)
    assert u[zero[-1] - 1][2] == pytest.approx(0.01)                           # held until then
    assert all(abs(u[k][2]) < 1e-15 for k in range(zero[-1], N))               # zero after


@pytest.mark.parametrize("faults", [None, {"sensor": {"attitude_bias_rad": [0.0, 0.0, 1e-4]}}])
def test_the_start_waits_for_a_controller_slow_to_start(tmp_path, faults):
    """A controller whose endpoints come 1.5 s after its node, reading the plant's wheel state
    beside the (sensed) attitude and answering a step once it has both. Through the fault
    node, the plant sees only the fault node's endpoints: unless that node waits for the
    controller before it answers the plant, step 0's wheel state goes out before the
    controller subscribes, and the loop waits for an answer that never comes."""
    res, bag = run(tmp_path, "slow", faults, loop={"input_timeout_s": 5.0}, adcs=False,
                   controller=["--start-delay", "1.5", "--wheels", "--then", "continue"])
    assert res.code == 0, res.message
    assert bag["/marsis/wheel_cmd"].step.tolist() == list(range(N + 1))       # every step answered
    assert int(bag["/marsis/wheels"].step.max()) == N


def test_faults_in_an_open_loop_run(tmp_path):
    """No controller: the fault node waits for none (``wait_for_controller``), passes the
    attitude on to the disturbance node and the run ends; before, it held step 0's attitude
    for a controller that never came and the run timed out."""
    res, bag = run(tmp_path, "open_faults", {"sensor": {"attitude_bias_rad": [0.0, 0.0, 1e-4]},
                                             "wheel_failure": {"wheel": "pitch", "from_s": 1.0, "kind": "stuck"}},
                   loop={"input_timeout_s": 5.0}, adcs=False)
    assert res.code == 0, res.message
    assert bag["/marsis/disturbance"].step.tolist() == list(range(N + 1))
    assert "/marsis/wheel_cmd" not in bag or len(bag["/marsis/wheel_cmd"].step) == 0
    np.testing.assert_allclose(bag["/marsis/attitude"]["pitch_rad"] - bag["/marsis/truth/attitude"]["pitch_rad"],
                               1e-4, atol=1e-9)
    assert events(bag, "wheel_failure") == [(int(round(1.0 / DT)), "wheel_failure", "plant")]
