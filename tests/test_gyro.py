"""The gyro model by its statistics: its Allan deviation recovers the angle random walk and the
rate random walk it was given (each point within the chi-square bounds of its equivalent degrees
of freedom), its Gauss-Markov bias has the given spread and correlation time, the shipped
triad's whole curve follows the analytic sum of its terms; quantisation never accumulates; the
scale factor and misalignment turn a known rate as stated; the draws are the seed's."""
import dataclasses

import numpy as np
import pytest

from marsis_sim.analysis.allan import chi2_bounds, edf, overlapping_avar
from marsis_sim.params import ParameterError, node_parameters
from marsis_sim.sensors.gyro import GyroParams, GyroTriad, allan_variance_gyro

from conftest import CONFIG


def shipped() -> GyroParams:
    return GyroParams.from_dict(node_parameters(CONFIG / "sensors.yaml", "sensors"))


def only(**figures) -> GyroParams:
    """The shipped triad with every error off but ``figures``."""
    zero = dict(angle_random_walk_rad_sqrt_s=0.0, rate_random_walk_rad_s_sqrt_s=0.0, bias_instability_rad_s=0.0,
                initial_bias_rad_s=np.zeros(3), scale_factor_error=np.zeros(3), misalignment_rad=np.zeros((3, 2)),
                quantization_rad=0.0)
    return dataclasses.replace(shipped(), **{**zero, **figures})


def at_rest(p: GyroParams, n: int) -> np.ndarray:
    return GyroTriad(p).run(np.zeros((n + 1, 3)))


def within_bounds(d, dt, m, expected_avar, noise):
    avar = overlapping_avar(d, dt, m)
    for a, mi, e in zip(avar, m, expected_avar):
        lo, hi = chi2_bounds(a, edf(d.size, int(mi), noise), 0.999)
        assert lo <= e <= hi, (mi * dt, a, e, lo, hi)
    return avar


def test_the_allan_deviation_recovers_the_angle_random_walk():
    N = 1.45e-6
    p = only(angle_random_walk_rad_sqrt_s=N)
    d = at_rest(p, 40000)
    m = np.array([1, 3, 10, 30, 100, 300, 1000])
    for axis in range(3):
        avar = within_bounds(d[:, axis], 0.1, m, N ** 2 / (m * 0.1), "white_fm")
    # the level read where a user reads it: the deviation at tau = 1 s, within 3 %
    assert abs(np.sqrt(avar[2] * 1.0) / N - 1) < 0.03


def test_the_allan_deviation_recovers_the_rate_random_walk():
    K = 2e-7
    p = only(rate_random_walk_rad_s_sqrt_s=K)
    d = at_rest(p, 60000)
    m = np.array([100, 300, 1000, 3000, 10000])
    for axis in range(3):
        within_bounds(d[:, axis], 0.1, m, K ** 2 * (m * 0.1) / 3, "random_walk_fm")


def test_the_bias_instability_is_a_gauss_markov_process_of_the_given_spread_and_time():
    sigma, tau = 2.4e-8, 30.0
    p = only(bias_instability_rad_s=sigma, bias_correlation_s=tau)
    d = at_rest(p, 200000)
    b = d / 0.1                                             # the bias itself (no other error)
    # spread: 200 000 samples over 20 000 s are ~ 20000 / (2 tau) = 333 independent stretches
    n_eff = b.shape[0] * 0.1 / (2 * tau)
    for axis in range(3):
        s = b[:, axis].std()
        assert abs(s / sigma - 1) < 4 / np.sqrt(2 * n_eff), s
        r = np.corrcoef(b[:-300, axis], b[300:, axis])[0, 1]      # lag 30 s: e^-1
        assert abs(r - np.exp(-1.0)) < 4 / np.sqrt(n_eff), r


def test_the_allan_deviation_recovers_the_bias_instability():
    """The Gauss-Markov bias's Allan variance (IEEE Std 952's closed form) through its rise
    (a rate random walk of 2 sigma^2 / T below T), its peak near 1.9 T and its fall (a white
    rate of 2 sigma^2 T above it): each point within the 99.9 % chi-square bounds, with the
    degrees of freedom of whichever of those two noises gives fewer (the conservative side)."""
    sigma, tau = 2.4e-8, 30.0
    p = only(bias_instability_rad_s=sigma, bias_correlation_s=tau)
    d = at_rest(p, 200000)
    m = np.array([30, 100, 300, 570, 1000, 3000])
    expected = allan_variance_gyro(p, m * 0.1)
    for axis in range(3):
        avar = overlapping_avar(d[:, axis], 0.1, m)
        for a, mi, e in zip(avar, m, expected):
            dof = min(edf(d.shape[0], int(mi), "white_fm"), edf(d.shape[0], int(mi), "random_walk_fm"))
            lo, hi = chi2_bounds(a, dof, 0.999)
            assert lo <= e <= hi, (axis, mi * 0.1, a, e, lo, hi)
    peak = m[np.argmax(expected)] * 0.1
    assert 1.5 * tau < peak < 2.5 * tau                     # the curve's peak where the form puts it


def test_the_shipped_triads_curve_follows_its_terms():
    p = shipped()
    d = at_rest(dataclasses.replace(p, initial_bias_rad_s=np.zeros(3)), 100000)
    m = np.array([1, 10, 100, 1000, 10000])
    avar = overlapping_avar(d[:, 0], 0.1, m)
    ratio = np.sqrt(avar / allan_variance_gyro(p, m * 0.1))
    assert np.all(np.abs(ratio - 1) < [0.05, 0.05, 0.1, 0.25, 0.6]), ratio


def test_quantisation_carries_its_remainder():
    q = 1e-6
    p = only(angle_random_walk_rad_sqrt_s=1e-6, quantization_rad=q)
    rate = np.full((20001, 3), 3.3e-5)
    d = GyroTriad(p).run(rate)
    assert np.allclose(d / q, np.round(d / q), atol=1e-9)   # whole pulses
    exact = GyroTriad(only(angle_random_walk_rad_sqrt_s=1e-6)).run(rate)
    err = np.cumsum(d, axis=0) - np.cumsum(exact, axis=0)
    assert np.abs(err).max() <= q                           # never more than one pulse behind


def test_scale_factor_and_misalignment_turn_a_known_rate():
    from marsis_sim.sensors.common import normals
    m = 2e-3
    p = only(scale_factor_error=np.array([1e-3, 0.0, 0.0]), misalignment_rad=np.array([[0.0, 0.0], [0.0, m],
                                                                                        [0.0, 0.0]]))
    assert np.allclose(normals(np.array([0.0, 1.0, 0.0]))[1], [-1.0, 0.0, 0.0])   # the y gyro's 2nd tilt: to -x
    w = np.array([0.01, 0.0, 0.0])
    d = GyroTriad(p).run(np.tile(w, (11, 1)))
    np.testing.assert_allclose(d[:, 0], 0.1 * 0.01 * 1.001, rtol=1e-12)
    np.testing.assert_allclose(d[:, 1], -0.1 * 0.01 * m / np.sqrt(1 + m * m), rtol=1e-12)   # y tilted m sees x
    assert np.all(d[:, 2] == 0.0)


def test_the_draws_are_the_seeds():
    p = shipped()
    a, b = at_rest(p, 3000), at_rest(p, 3000)
    assert np.array_equal(a, b)
    c = at_rest(dataclasses.replace(p, seed=2), 3000)
    assert not np.array_equal(a, c)


def test_bad_figures_are_one_clear_line():
    p = node_parameters(CONFIG / "sensors.yaml", "sensors")
    p["gyros"]["axes_body"] = [1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]
    with pytest.raises(ParameterError, match="gyros.axes_body' must hold three unit vectors that span"):
        GyroParams.from_dict(p)
    p = node_parameters(CONFIG / "sensors.yaml", "sensors")
    p["gyros"]["angle_random_walk_rad_sqrt_s"] = 0.5
    with pytest.raises(ParameterError, match=r"angle_random_walk_rad_sqrt_s' = 0.5 is outside the allowed range"):
        GyroParams.from_dict(p)
