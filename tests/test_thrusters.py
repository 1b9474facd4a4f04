"""The reaction control thrusters (physics.thrusters) and the flight software's allocation and
off-loading (marsis_adcs.thrusters), both read from ros_ws/config/thrusters.yaml: analytic
arms, the layout's torque authority in pairs, the minimum pulse, propellant, and an
off-loading whose propellant is the pure couple's analytic minimum."""
from __future__ import annotations

import numpy as np
import pytest

from conftest import CONFIG


@pytest.fixture(scope="module")
def params():
    from marsis_sim.params import node_parameters
    return node_parameters(CONFIG / "thrusters.yaml", "plant")


@pytest.fixture(scope="module")
def plant_set(params):
    from marsis_sim.physics.thrusters import ThrusterParams, ThrusterSet
    return ThrusterSet(ThrusterParams.from_dict(params), com_bus_m=(0.01, -0.05, 0.02))


def test_arms_forces_and_the_layouts_authority(params, plant_set):
    from scipy.optimize import nnls
    from marsis_sim.physics.thrusters import ThrusterParams, ThrusterSet
    s = plant_set
    assert s.n == 8 and s.p.thrust_n == 10.0
    r = np.array([0.75, -0.7, 0.9]) - np.array([0.01, -0.05, 0.02])
    np.testing.assert_allclose(s.arm[:, 0], np.cross(r, np.array([-1.0, 0.0, 1.0]) / np.sqrt(2)), rtol=1e-15)
    centred = ThrusterSet(ThrusterParams.from_dict(params))       # about the layout's own centre: in pairs
    for axis in range(3):
        for sign in (1.0, -1.0):
            tau = np.zeros(3)
            tau[axis] = sign
            t, res = nnls(centred.arm, tau)
            assert res < 1e-12 and np.count_nonzero(t > 1e-12) == 2, (axis, sign, t)   # a pair
            f = centred.D @ t
            if axis == 1:                                        # about Y: a pure couple
                assert np.linalg.norm(f) < 1e-12
    rng = np.random.default_rng(3)
    for tau in rng.normal(size=(50, 3)):                         # any direction, by positive pulses
        assert nnls(s.arm, tau)[1] < 1e-10


def test_pulses_propellant_and_the_periods_mean(plant_set):
    from marsis_sim.physics.thrusters import G0_M_S2, orbit_drift_bound_m
    s, dt = plant_set, 0.1
    cmd = np.array([0.005, 0.01, 0.05, 0.2, -0.1, 0.0, 0.0999, 0.1])
    p = s.pulses(cmd, dt)
    np.testing.assert_array_equal(p, [0.0, 0.01, 0.05, 0.1, 0.0, 0.0, 0.0999, 0.1])     # MIB 10 ms, at most dt
    tau, f = s.mean_torque_force(p, dt)
    np.testing.assert_allclose(tau, 10.0 / dt * s.arm @ p, rtol=1e-15)
    assert s.propellant_kg(p) == pytest.approx(10.0 * p.sum() / (290.0 * G0_M_S2), rel=1e-15)
    assert s.propellant_kg(np.full(8, 1.0)) == pytest.approx(0.028131, rel=1e-4)         # 80 N s at 290 s
    with pytest.raises(ValueError, match="8 finite numbers"):
        s.pulses([0.1] * 7, dt)
    # the neglected orbit effect, bounded: 10 N s on 1100 kg near a 9.75 h orbit's mean motion
    assert 500.0 < orbit_drift_bound_m(10.0, 1100.0, 2 * np.pi / 35096.0) < 1500.0


def test_the_flight_softwares_allocation_through_the_plants_thrusters(params, plant_set):
    """Two readings of one file: the flight software's allocation, fired by the plant's
    thrusters, gives the torque it asked for (to the bit's rounding where no pulse is cut)."""
    from marsis_adcs.thrusters import ThrusterConfig, allocate_thrusters
    cfg = ThrusterConfig.from_dict(params, com_bus_m=(0.01, -0.05, 0.02))
    assert list(cfg.names) == plant_set.names
    from scipy.optimize import nnls
    rng = np.random.default_rng(7)
    checked = 0
    for tau in rng.normal(scale=5.0, size=(40, 3)):
        raw = nnls(cfg.thrust_n * cfg.arm_body_m, tau * 0.1)[0]
        t = allocate_thrusters(cfg, tau, 0.1)
        got, _ = plant_set.mean_torque_force(plant_set.pulses(t, 0.1), 0.1)
        if raw.max() < 0.1 and (raw[raw > 0] >= 0.01).all():        # nothing cut, nothing dropped
            np.testing.assert_allclose(got, tau, atol=1e-9)
            checked += 1
    assert checked >= 10
    big = allocate_thrusters(cfg, [0.0, 500.0, 0.0], 0.1)                  # beyond authority: capped, same direction
    got, _ = plant_set.mean_torque_force(plant_set.pulses(big, 0.1), 0.1)
    assert big.max() == pytest.approx(0.1) and got[1] > 0 and abs(got[0]) + abs(got[2]) < 1e-9
    assert not allocate_thrusters(cfg, [1e-4, 0.0, 0.0], 0.1).any()       # below the minimum pulse


def test_an_off_loading_takes_the_momentum_down_at_the_pure_couples_propellant(params, plant_set):
    """20 N m s about Y (the wheels holding the attitude: the thrusters' torque goes into them),
    off-loaded from start_nms down to stop_nms: it ends where it should, no faster than the
    torque limit allows, and uses the propellant of a pure couple, dH / (arm Isp g0)."""
    from marsis_adcs.thrusters import ThrusterAllocator, ThrusterConfig, Unloading, UnloadingParams
    from marsis_sim.physics.thrusters import G0_M_S2
    cfg = ThrusterConfig.from_dict(params, com_bus_m=(0.0, 0.0, 0.0))
    from marsis_sim.physics.thrusters import ThrusterParams, ThrusterSet
    thr = ThrusterSet(ThrusterParams.from_dict(params))
    law = Unloading(UnloadingParams(start_nms=15.0, stop_nms=1.0, gain_per_s=0.05, max_torque_nm=0.5))
    alloc = ThrusterAllocator(cfg)
    h, dt, used, steps = np.array([0.0, 20.0, 0.0]), 0.1, 0.0, 0
    while steps < 20000:
        p = thr.pulses(alloc.on_times(law.torque(h), dt), dt)
        tau, _ = thr.mean_torque_force(p, dt)
        h = h + tau * dt
        used += thr.propellant_kg(p)
        steps += 1
        if not law.active:
            break
    mib = 10.0 * 0.01 * 2 * abs(thr.arm[1]).max()                   # a pair's minimum impulse: 0.22 N m s
    assert 1.0 - mib < np.linalg.norm(h) < 1.0 and abs(h[0]) + abs(h[2]) < 1e-9
    assert steps * dt >= (20.0 - 1.0) / 0.5 - dt                              # no faster than the limit
    arm = abs(thr.arm[1]).max()                                               # 1.096 m: each of the couple
    assert used == pytest.approx((20.0 - np.linalg.norm(h)) / (arm * 290.0 * G0_M_S2), rel=1e-9)
    with pytest.raises(ValueError, match="unloading.stop_nms"):
        UnloadingParams.from_dict({"unloading": {"start_nms": 1.0, "stop_nms": 2.0, "gain_per_s": 0.1,
                                                 "max_torque_nm": 0.1}})


def test_bad_thruster_parameters_name_the_key(params):
    import copy
    from marsis_sim.params import ParameterError
    from marsis_sim.physics.thrusters import ThrusterParams
    bad = copy.deepcopy(params)
    bad["thrusters"]["units"]["thr_3"]["direction_body"] = [1.0, 1.0, 0.0]
    with pytest.raises(ParameterError, match=r"'thrusters.units.thr_3.direction_body' = \[1.0, 1.0, 0.0\]: a unit vector"):
        ThrusterParams.from_dict(bad)
    bad = copy.deepcopy(params)
    bad["thrusters"]["isp_s"] = -5.0
    with pytest.raises(ParameterError, match="thrusters.isp_s"):
        ThrusterParams.from_dict(bad)


def test_an_off_loading_in_the_loop_holds_the_attitude(installed_kernel):
    """The flexible plant in nadir hold with 8.5 N m s in its pitch wheel, the flight software
    off-loading it with the thrusters (marsis_adcs.inprocess.unloading_controller): the pulses'
    torque joins the plant's external torque, the wheels take the momentum out as they hold the
    attitude, and it ends below the stop, with the attitude held to a few arcseconds and the
    propellant within 1 % of the pure couple's minimum for the momentum removed (the centre of
    mass is not the layout's centre, so the allocation mixes a little)."""
    from marsis_adcs.config import load_params_files
    from marsis_adcs.inprocess import unloading_controller
    from marsis_sim.analysis.metrics import ARCSEC_RAD
    from marsis_sim.params import deep_update, node_parameters, plant_parameters
    from marsis_sim.physics.plant_model import PlantModel
    from marsis_sim.physics.thrusters import G0_M_S2
    from marsis_sim.simulate import simulate
    thr = node_parameters(CONFIG / "thrusters.yaml", "plant")
    pp = deep_update(plant_parameters("calibrated", CONFIG), thr)
    pp["plant"]["initial"]["wheel_speed_rad_s"] = [0.0, 0.0, 8.5 / 0.2]
    plant = PlantModel(pp)
    com = plant.sc.vehicle.com_bus_m.tolist()
    ap = load_params_files([CONFIG / f for f in ("timing.yaml", "spacecraft.yaml", "adcs_inertia_calibrated.yaml",
                                                 "adcs.yaml", "thrusters.yaml")])
    ap["unloading"] = {"start_nms": 8.0, "stop_nms": 1.0, "gain_per_s": 0.02, "max_torque_nm": 0.1, "com_bus_m": com}
    fsw = unloading_controller(ap, 0.1)
    tr = simulate(plant, 0.1, 1500, fsw)
    h = tr.wheel_momentum_nms
    ended = int(np.argmax(np.linalg.norm(h, axis=1) < 1.0))
    assert 0 < ended and not fsw.unloading.active
    assert ended * 0.1 >= (8.5 - 1.0) / 0.1 - 1.0                          # no faster than 0.1 N m
    assert np.abs(h[-1]).max() < 1.0 and tr.thruster_on_s.shape == (1500, 8)
    err = np.abs(tr.euler_rad).max(axis=0) / ARCSEC_RAD
    assert err.max() < 30.0, err                        # held while it is off-loaded (measured 16 arcsec)
    removed = float(np.linalg.norm(h[0]) - np.linalg.norm(h[ended]))
    ideal = removed / (abs(plant.thrusters.arm[2]).max() * 290.0 * G0_M_S2)
    assert ideal <= tr.propellant_kg < 1.01 * ideal, (tr.propellant_kg, ideal)      # measured 1.0005


@pytest.mark.integration
def test_the_off_loading_scenario_through_ros_is_the_in_process_one_to_the_bit(tmp_path, installed_kernel):
    """nadir_unloading through the nodes (the flight software's thruster on-times in its wheel
    command, the plant firing them and publishing /marsis/thrusters) and in process (the same
    parameters, marsis_adcs.inprocess.unloading_controller): every attitude, wheel momentum,
    pulse and the propellant are the same numbers; the momentum ends below the stop."""
    from conftest import ROOT
    from marsis_adcs.inprocess import unloading_controller
    from marsis_sim.bag.reader import decoded
    from marsis_sim.launch import Scenario, run_scenario
    from marsis_sim.physics.plant_model import PlantModel
    from marsis_sim.scenario.derived import plant_parameters
    from marsis_sim.simulate import simulate
    import yaml
    d = yaml.safe_load((ROOT / "ros_ws/scenarios/nadir_unloading.yaml").read_text())
    d.update(duration_s=140.0, params_dir=str(CONFIG))
    sc = Scenario.from_dict(d, tmp_path / "u.yaml", tmp_path / "bags")
    res = run_scenario(sc, quiet=True)
    assert res.code == 0, res.message
    m = decoded(res.bag_dir, topics=["/marsis/attitude", "/marsis/wheels", "/marsis/thrusters"])
    n = int(round(sc.duration_s / sc.step_s))
    tr = simulate(PlantModel(plant_parameters(sc)), sc.step_s, n, unloading_controller(sc.merged["adcs"], sc.step_s))
    np.testing.assert_array_equal([[a.roll_rad, a.pitch_rad, a.yaw_rad] for a in m["/marsis/attitude"]], tr.euler_rad)
    np.testing.assert_array_equal([list(w.momentum_nms) for w in m["/marsis/wheels"]], tr.wheel_momentum_nms)
    thr = m["/marsis/thrusters"]
    assert len(thr) == n + 1 and list(thr[0].thruster_names) == [f"thr_{i}" for i in range(1, 9)]
    np.testing.assert_array_equal([list(t.on_time_s) for t in thr[1:]], tr.thruster_on_s)
    assert thr[-1].propellant_used_kg == tr.propellant_kg > 0.004
    assert np.linalg.norm(tr.wheel_momentum_nms[-1]) < 1.0


def test_thruster_commands_to_a_plant_without_thrusters_are_refused(installed_kernel):
    from marsis_sim.params import plant_parameters
    from marsis_sim.physics.plant_model import PlantModel
    from marsis_sim.simulate import simulate
    plant = PlantModel(plant_parameters("calibrated", CONFIG))
    assert plant.thrusters is None
    with pytest.raises(ValueError, match="the plant has no thrusters"):
        simulate(plant, 0.1, 3, lambda out: (np.zeros(3), np.full(8, 0.05)))
    tr = simulate(PlantModel(plant_parameters("calibrated", CONFIG)), 0.1, 3, lambda out: (np.zeros(3), np.zeros(8)))
    assert tr.thruster_on_s is None and tr.propellant_kg == 0.0        # nothing asked of them: fine


def test_a_periapsis_pass_in_inertial_pointing_builds_momentum_that_the_thrusters_take_out(installed_kernel):
    """inertial_orbit_unloading's first 5000 s: after the slew (1131 s) the off-loading takes out what the
    capture left (the body's orbit-rate momentum); then the pass through periapsis (1500 s) at
    45 deg off the vertical builds momentum by the gravity gradient until it crosses the 0.5 N m s
    start (measured at 1704 s) and the thrusters bring it below 0.2; the attitude meanwhile held
    to 0.01 deg of the target (measured 0.0053); the propellant the plant counts is the
    software's own count."""
    from helpers.inprocess import run_scenario_in_process, shipped_scenario
    trace = []
    tr, fsw = run_scenario_in_process(shipped_scenario("inertial_orbit_unloading", None, duration_s=5000.0), lambda f, out: trace.append(
        (f.software.mode, f.software.unloader.active, f.last.law.attitude_error_angle_rad if f.last else 0.0)))
    ev = [(e["step"], e["code"]) for e in tr.events if e["code"].startswith("unloading")]
    assert [c for _, c in ev] == ["unloading_started", "unloading_ended"] * 2, ev
    A = fsw.software.wheels_all.axes_body
    H = np.linalg.norm(tr.wheel_momentum_nms @ A.T, axis=1)
    k_end1, k_gg, k_end2 = ev[1][0], ev[2][0], ev[3][0]
    assert 1500 < k_gg < 2000 and H[k_gg] >= 0.5 > H[k_end1 + 1]                     # the pass built it
    assert H[k_end2] < 0.2 and H[k_end1:k_gg].min() < 0.2
    during = [a for m, act, a in trace if act]
    assert len(during) > 100 and max(during) < np.radians(0.01), np.degrees(max(during))
    assert 0.0 < tr.propellant_kg < 0.01
    assert fsw.software.propellant_kg == pytest.approx(tr.propellant_kg, rel=1e-12)
    ended = [e["text"] for e in tr.events if e["code"] == "unloading_ended"][-1]
    assert "deg of its command meanwhile" in ended and "kg of propellant" in ended       # the report, said
