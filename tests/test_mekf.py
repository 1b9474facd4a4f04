"""The flight software's gyro-stellar MEKF verified as an estimator is: over a Monte Carlo of
runs with the simulator's gyro and star tracker models (the filter's error models: angle and
rate random walk, white tracker noise; the bias at switch-on drawn from the filter's prior),
its normalised estimation error squared (NEES, 6 states) and its normalised innovations
squared (NIS, 3 per update) stay within their chi-square bounds; a measurement's latency
costs nothing (the time-tagged update gives the estimate an immediate one gives); through a
star tracker outage it propagates on the gyros, its covariance grows as the random walks say
and its error stays inside it."""
import dataclasses

import numpy as np
from scipy.stats import chi2

from marsis_adcs.estimation import EstimatorParams, GyroStellarMEKF, _conj, _dq, _mul
from marsis_sim.params import node_parameters
from marsis_sim.sensors.gyro import GyroParams, GyroTriad
from marsis_sim.sensors.star_tracker import StarTracker, StarTrackerParams

from conftest import CONFIG

DT, STR_EVERY = 0.1, 5                      # 10 Hz gyros, 2 Hz trackers
W_TRUE = np.array([1.0e-3, -5.0e-4, 1.06e-3])   # the body's constant rate [rad/s]
Q0 = np.array([0.2, -0.3, 0.1, 0.927])
Q0 = Q0 / np.linalg.norm(Q0)
ARW, RRW, B0 = 1.45e-6, 2.0e-9, 2.4e-7
SIG0 = 1e-3


def sensors(run: int):
    p = node_parameters(CONFIG / "sensors.yaml", "sensors")
    rng = np.random.default_rng([2026, run])
    g = dataclasses.replace(GyroParams.from_dict(p), angle_random_walk_rad_sqrt_s=ARW,
                            rate_random_walk_rad_s_sqrt_s=RRW, bias_instability_rad_s=0.0,
                            initial_bias_rad_s=rng.normal(0.0, B0, 3), scale_factor_error=np.zeros(3),
                            misalignment_rad=np.zeros((3, 2)), quantization_rad=0.0, seed=100 + run)
    trackers = [StarTracker(dataclasses.replace(StarTrackerParams.from_dict(p, n), bias_rad=np.zeros(3),
                                                low_frequency_rad=np.zeros(3), seed=200 + 2 * run + i), i)
                for i, n in enumerate(("str_a", "str_b"))]
    return GyroTriad(g), trackers, rng.normal(0.0, SIG0, 3)


def estimator(trackers) -> EstimatorParams:
    return EstimatorParams(np.eye(3), DT, ARW, RRW,
                           {t.p.name: (t.q_bs, np.array([t.p.noise_cross_boresight_rad] * 2
                                                        + [t.p.noise_about_boresight_rad])) for t in trackers},
                           SIG0, B0)


def q_true(t):
    return _mul(Q0, _dq(W_TRUE * t))


def run(index: int, seconds: float, latency_steps: int = 2, outage=(None, None), every: int = 1):
    """One run: the NEES every ``every`` steps, the NIS, the final estimate, and per step the
    attitude error and its filter sigma."""
    gyro, trackers, err0 = sensors(index)
    f = GyroStellarMEKF(estimator(trackers), 0.0, _mul(q_true(0.0), _dq(-err0)))
    far, sun = np.array([0.0, 0.0, 1e12]), np.array([0.0, 0.0, 1.0])
    pending, nees, sig = [], [], []
    n = int(round(seconds / DT))
    for k in range(n):
        t1 = (k + 1) * DT
        f.gyro(gyro.sample(W_TRUE, W_TRUE))
        if k % STR_EVERY == STR_EVERY - 1 and not (outage[0] is not None and outage[0] <= t1 < outage[1]):
            for st in trackers:                         # taken now, delivered latency_steps later
                m = st.measure(k, t1, q_true(t1), far, sun, 3389.5e3)
                pending.append((k + latency_steps, st.p.name, m))
        for item in [x for x in pending if x[0] == k]:
            f.star_tracker(item[1], item[2].t_s, item[2].q_mci_to_st)
            pending.remove(item)
        d = _mul(_conj(f.q_mci_to_body), q_true(t1))
        d = d if d[3] >= 0 else -d
        e = np.concatenate([2 * d[:3], gyro.p.initial_bias_rad_s + np.array(gyro.walk) - f.bias_rad_s])
        if k % every == every - 1:
            nees.append(float(e @ np.linalg.solve(f.covariance, e)))
        sig.append((np.abs(e[:3]), np.sqrt(np.diag(f.covariance)[:3])))
    f.bias_error_rad_s = e[3:]
    return np.array(nees), np.array(f.nis), f, sig


def test_nees_and_nis_are_within_their_chi_square_bounds_and_the_bias_converges():
    """100 runs of 100 s: the ensemble mean NEES at each tracker update (after the first 10 s)
    inside its two-sided 95 % chi-square interval (6 M degrees of freedom, / M) at >= 90 % of
    the updates, and its grand mean within 6 +/- 3 sigma of its own sampling spread; the same
    for the NIS (3 per update); the gyro bias, drawn with a 2.4e-7 rad/s spread, known at the
    end within 15 % of its Cramer-Rao bound, its ensemble error consistent with its sigma."""
    M, seconds = 100, 100.0
    nees, nis, bias_err, bias_sig = [], [], [], []
    for r in range(M):
        a, b, f, _ = run(r, seconds, every=STR_EVERY)
        nees.append(a)
        nis.append(b)
        bias_err.append(f.bias_error_rad_s)
        bias_sig.append(np.sqrt(np.diag(f.covariance)[3:]))
    nees, nis = np.array(nees), np.array(nis)
    steps = nees[:, 20:]                                     # after the first 10 s of updates
    mean_k = steps.mean(axis=0)                              # the ensemble mean at each update
    lo, hi = chi2.ppf([0.025, 0.975], 6 * M) / M
    inside = np.mean((mean_k >= lo) & (mean_k <= hi))
    assert inside >= 0.9, (inside, mean_k.min(), mean_k.max(), lo, hi)
    # the grand mean: M x updates NEES values, correlated in time; its spread is bounded by
    # that of one update's ensemble mean (sqrt(12 / M)), so 6 +/- 3 of those
    assert abs(steps.mean() - 6.0) < 3 * np.sqrt(12.0 / M), steps.mean()
    nis_k = nis.mean(axis=0)
    lo3, hi3 = chi2.ppf([0.025, 0.975], 3 * M) / M
    assert np.mean((nis_k >= lo3) & (nis_k <= hi3)) >= 0.9
    assert abs(nis.mean() - 3.0) < 3 * np.sqrt(6.0 / M) / np.sqrt(nis.shape[1] / 10), nis.mean()
    bias_err, bias_sig = np.array(bias_err), np.array(bias_sig)
    # the bias converges as information allows: with the attitude known perfectly at all
    # times, the angle random walk alone bounds it (1/sigma^2 = 1/B0^2 + T/ARW^2, the
    # Cramer-Rao bound: 1.24e-7 rad/s at 100 s); the trackers' noise leaves it a little above
    crb = 1.0 / np.sqrt(1.0 / B0 ** 2 + seconds / ARW ** 2)
    assert np.all(bias_sig >= crb) and np.all(bias_sig < 1.15 * crb), (bias_sig.min(), bias_sig.max(), crb)
    z2 = np.sum((bias_err / bias_sig) ** 2)                 # 3 M normalised squares
    lo_b, hi_b = chi2.ppf([0.0025, 0.9975], 3 * M)
    assert lo_b < z2 < hi_b, (z2, lo_b, hi_b)


def test_latency_costs_nothing():
    # 30.2 s: the last measurements (taken at 30 s) delivered 0.2 s late, within the run
    _, nis_late, late, _ = run(0, 30.2, latency_steps=2)
    _, nis_now, now, _ = run(0, 30.2, latency_steps=0)
    assert len(nis_late) == len(nis_now) == 120
    np.testing.assert_allclose(late.q_mci_to_body, now.q_mci_to_body, rtol=0, atol=1e-12)
    np.testing.assert_allclose(late.bias_rad_s, now.bias_rad_s, rtol=0, atol=1e-15)
    np.testing.assert_allclose(late.covariance, now.covariance, rtol=1e-9, atol=1e-24)


def test_an_outage_propagates_on_the_gyros_and_stays_inside_its_covariance():
    seconds, gap = 180.0, (60.0, 150.0)
    _, _, f, sig = run(3, seconds, outage=gap)
    k0, k1 = int(gap[0] / DT), int(gap[1] / DT) - 1
    s0, s1 = sig[k0][1], sig[k1][1]
    assert np.all(s1 > 3 * s0)                                # the covariance grows through the gap ...
    # ... as the angle random walk alone would at least: sigma^2 grows by ARW^2 t
    assert np.all(s1 ** 2 - s0 ** 2 >= 0.9 * ARW ** 2 * (gap[1] - gap[0]))
    err = np.array([e for e, _ in sig[k0:k1]])
    bound = np.array([s for _, s in sig[k0:k1]])
    assert np.all(err < 4 * bound)                          # the error inside its 4 sigma all along
    assert sig[-1][1].max() < 0.5 * s1.max()                  # and the trackers' return pulls it back
