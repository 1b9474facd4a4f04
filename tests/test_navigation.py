"""The flight software's attitude determination (marsis_adcs.navigation) in the closed loop with
the simulator's sensors (the in-process composition the sensors node and the ADCS node make
through their topics): its mounting drawing is the simulator's, it starts at the first valid
star tracker measurement, and with sensors whose errors are those the filter models it is
consistent (its attitude error normalised by its own covariance a chi-square of 3), while it
holds the attitude to arcseconds."""
import dataclasses

import numpy as np
import pytest
from scipy.stats import chi2

from marsis_adcs.allocation import WheelConfig, allocate
from marsis_adcs.config import ConfigError, load_params_file
from marsis_adcs.control_law import NadirHoldLaw
from marsis_adcs.navigation import AttitudeDetermination, NavigationParams, tracker_mounting
from marsis_sim.analysis.metrics import ARCSEC_RAD
from marsis_sim.analysis.pointing import attitude_error_rad
from marsis_sim.params import node_parameters
from marsis_sim.physics.plant_model import PlantModel
from marsis_sim.sensors.star_tracker import StarTrackerParams
from marsis_sim.sensors.suite import SensorSuite, sun_direction_mci

from conftest import CONFIG, adcs_params, plant_params

DT = 0.1


def fsw_params(sensors: dict | None = None) -> dict:
    """The ADCS's parameters with its sensors' datasheet (default: the shipped sensors.yaml)."""
    p = adcs_params()
    p["sensors"] = sensors if sensors is not None else load_params_file(CONFIG / "sensors.yaml", "sensors")
    return p


def modelled_only(p: dict) -> dict:
    """The shipped sensors with only the errors the filter models: the gyros' angle and rate
    random walks, the trackers' white noise."""
    p = {k: (dict(v) if isinstance(v, dict) else v) for k, v in p.items()}
    g = dict(p["gyros"], bias_instability_rad_s=0.0, scale_factor_error=[0.0] * 3, misalignment_rad=[0.0] * 6,
             quantization_rad=0.0)
    p["gyros"] = g
    p["star_trackers"] = {n: dict(t, bias_rad=[0.0] * 3, low_frequency_rad=[0.0] * 3)
                          for n, t in p["star_trackers"].items()}
    return p


def closed_loop(seconds: float, sensors: dict, seed: int = 0, draw_bias: bool = False):
    """The plant, the simulator's sensors and the flight software (navigation, law, allocation)
    stepped together; per step after the start: (AKE rotation vector, its 1-sigma, true Euler)."""
    g = dict(sensors["gyros"], seed=sensors["gyros"]["seed"] + seed)
    if draw_bias:                            # the switch-on bias drawn from the filter's own prior
        sig = fsw_params()["estimation"]["initial_bias_sigma_rad_s"]
        g["initial_bias_rad_s"] = np.random.default_rng([7, seed]).normal(0.0, sig, 3).tolist()
    sensors = dict(sensors, gyros=g,
                   star_trackers={n: dict(t, seed=t["seed"] + 10 * seed) for n, t in sensors["star_trackers"].items()})
    ap = fsw_params(sensors)                 # the datasheet says what the sensors are
    nav = AttitudeDetermination(NavigationParams.from_dict(ap))
    law, wheels = NadirHoldLaw.from_dict(ap), WheelConfig.from_dict(ap)
    m = PlantModel(plant_params())
    m.prepare(DT)
    suite = SensorSuite(sensors, DT, 3389.5e3, sun_direction_mci(sensors))
    w_prev, rows, first = None, [], None
    for k in range(int(round(seconds / DT)) + 1):
        out = m.outputs()
        gyro, trk = [], []
        if k > 0:
            r = suite.step(k - 1, k * DT, w_prev, out.omega_body_mci_rad_s, out.q_mci_to_body, out.orbit.r_mci_m)
            gyro = [(t, np.asarray(d) / suite.gyro.dt) for t, d in r.gyro]
            trk = [(n, x.t_s, x.valid, x.q_mci_to_st) for n, x in r.trackers]
        w_prev = out.omega_body_mci_rad_s
        est = nav.step(gyro, trk, out.orbit.q_mci_to_lvlh)
        u = np.zeros(3)
        if est.valid:
            first = k if first is None else first
            o = law.compute(est.q_lvlh_to_body_est, est.omega_body_mci_rad_s_est, out.orbit.lvlh_rate_rad_s,
                            out.orbit.lvlh_accel_rad_s2)
            u = allocate(wheels, o.torque_body_nm, np.asarray(out.wheel_momentum_nms), DT).motor_torque_nm
            rows.append((attitude_error_rad(out.q_lvlh_to_body, est.q_lvlh_to_body_est)[0],
                         np.sqrt(np.diag(est.covariance)[:3]), np.asarray(out.euler_rad)))
        m.step(DT, u, np.zeros(3))
    e, s, eu = (np.array([r[i] for r in rows]) for i in range(3))
    return first, e, s, eu, est, nav


def test_the_flight_softwares_mounting_drawing_is_the_simulators():
    sp = node_parameters(CONFIG / "sensors.yaml", "sensors")
    for name in ("str_a", "str_b"):
        t = StarTrackerParams.from_dict(sp, name)
        np.testing.assert_allclose(tracker_mounting(t.boresight_body, t.roll_rad), t.q_body_to_st(), atol=1e-15)
    rng = np.random.default_rng(1)
    for _ in range(20):
        b = rng.normal(size=3)
        b /= np.linalg.norm(b)
        roll = float(rng.uniform(-np.pi, np.pi))
        t = dataclasses.replace(StarTrackerParams.from_dict(sp, "str_a"), boresight_body=b, roll_rad=roll)
        q1, q2 = tracker_mounting(b, roll), t.q_body_to_st()
        assert min(np.abs(q1 - q2).max(), np.abs(q1 + q2).max()) < 1e-14


def test_it_starts_at_the_first_valid_tracker_measurement_and_is_consistent():
    """The shipped trackers take their first measurement at 0.5 s and deliver it 0.25 s later
    (step 8, the first period ending after 0.75 s): no estimate before. With only modelled
    errors (the switch-on bias drawn from the filter's prior), over 16 closed-loop runs of 60 s:
    the innovations and the estimate are consistent: the ensemble mean NIS of each update
    inside its 95 % chi-square interval at >= 85 % of the updates, its grand mean 3 within 0.2;
    the ensemble mean NEES of the attitude (3 dof) inside the same interval at >= 85 % of the
    sampled steps from 20 s on, its grand mean 3 within one step's spread (sqrt(6 / M)).
    Measured: NIS 2.98, NEES 2.85."""
    sensors = modelled_only(node_parameters(CONFIG / "sensors.yaml", "sensors"))
    M, nees, nis = 16, [], []
    for seed in range(M):
        first, e, s, _, est, nav = closed_loop(60.0, sensors, seed, draw_bias=True)
        assert first == 8 and est.valid
        nees.append(((e / s) ** 2).sum(axis=1)[192::10])     # from step 200 (the rows start at step 8)
        nis.append(nav.f.nis)
    n = min(len(x) for x in nis)
    nis_k = np.array([x[:n] for x in nis]).mean(axis=0)
    lo3, hi3 = chi2.ppf([0.025, 0.975], 3 * M) / M
    assert np.mean((nis_k > lo3) & (nis_k < hi3)) >= 0.85
    assert abs(nis_k.mean() - 3.0) < 0.2, nis_k.mean()
    k_mean = np.array(nees).mean(axis=0)
    assert np.mean((k_mean > lo3) & (k_mean < hi3)) >= 0.85, (k_mean, lo3, hi3)
    assert abs(k_mean.mean() - 3.0) < np.sqrt(6.0 / M), k_mean.mean()


def test_the_flown_loop_holds_the_attitude_to_arcseconds():
    """The shipped sensors, biases and all: the estimate's error is the trackers' unmodelled
    misalignment (a few arcsec), and the loop holds each axis within 20 arcsec of LVLH."""
    first, e, s, eu, _, _ = closed_loop(120.0, node_parameters(CONFIG / "sensors.yaml", "sensors"))
    ake = np.sqrt((e[300:] ** 2).mean(axis=0)) / ARCSEC_RAD
    ape = np.abs(eu[300:]).max(axis=0) / ARCSEC_RAD
    assert np.all(ake < 15.0) and ake.max() > 1.0, ake            # arcseconds, and not the truth
    assert np.all(ape < 20.0), ape


def test_without_the_datasheet_the_flight_software_says_what_it_needs():
    with pytest.raises(ConfigError, match="sensors.yaml"):
        NavigationParams.from_dict(adcs_params())
    p = fsw_params()
    p["sensors"]["gyros"]["axes_body"] = [1.0, 0, 0, 1.0, 0, 0, 0, 0, 1.0]
    with pytest.raises(ConfigError, match="independent"):
        NavigationParams.from_dict(p)


def test_through_a_blinding_it_propagates_on_the_gyros_and_recovers():
    """str_a blinded from 20 to 110 s, str_b from 50 to 80 s: while both are blind the attitude
    covariance grows at least as the angle random walk says, the error stays inside 4 sigma, and
    once a tracker is back the covariance falls again; the measurements inside a window are
    invalid (status 'blinded'), only there."""
    sp = modelled_only(node_parameters(CONFIG / "sensors.yaml", "sensors"))
    sp["star_trackers"]["str_a"].update(blinded_from_s=20.0, blinded_until_s=110.0)
    sp["star_trackers"]["str_b"].update(blinded_from_s=50.0, blinded_until_s=80.0)
    first, e, s, _, _, nav = closed_loop(130.0, sp)
    k = lambda t: int(round(t / DT)) - first                  # noqa: E731  (rows start at the first estimate)
    s0, s1 = s[k(50.0)], s[k(80.0) - 1]
    arw = sp["gyros"]["angle_random_walk_rad_sqrt_s"]
    assert np.all(s1 ** 2 - s0 ** 2 >= 0.9 * arw ** 2 * 30.0)
    assert np.all(np.abs(e[k(50.0):k(80.0)]) < 4 * s[k(50.0):k(80.0)])
    assert np.all(s[k(100.0)] < s1)                           # str_b back: it falls again
    from marsis_sim.sensors.star_tracker import StarTracker, StarTrackerParams
    st = StarTracker(StarTrackerParams.from_dict(sp, "str_a"))
    q, r, sun = np.array([0.0, 0.0, 0.0, 1.0]), np.array([0.0, 0.0, 1e9]), np.array([1.0, 0.0, 0.0])
    whys = [st.measure(i, t, q, r, sun, 3389.5e3).why for i, t in enumerate((19.9, 20.0, 109.9, 110.0))]
    assert whys[1:3] == ["blinded", "blinded"] and "blinded" not in (whys[0], whys[3])


def test_a_bad_blinding_window_is_one_line():
    from marsis_sim.params import ParameterError
    from marsis_sim.sensors.star_tracker import StarTrackerParams
    sp = node_parameters(CONFIG / "sensors.yaml", "sensors")
    sp["star_trackers"]["str_a"].update(blinded_from_s=30.0, blinded_until_s=20.0)
    with pytest.raises(ParameterError, match=r"'star_trackers.str_a.blinded_until_s' = 20 is before"):
        StarTrackerParams.from_dict(sp, "str_a")
    sp["star_trackers"]["str_a"].update(blinded_from_s=-1.0)
    with pytest.raises(ParameterError, match=r"blinded_from_s"):
        StarTrackerParams.from_dict(sp, "str_a")
