"""The random fault paths hold their statistics (sil/faults.py): sensor noise has the stated
spread, no mean and no memory from step to step; a bias shifts the mean by itself; the
command-drop rate equals its probability within the binomial bound, 0 and 1 exactly; every
draw comes from (seed, step) alone. Each bound is a 1e-4 two-sided tail of the statistic's
distribution, so a correct path fails it about once in ten thousand runs, and the draws are
seeded: these tests are deterministic."""
from __future__ import annotations

import numpy as np
import pytest
from scipy import stats

from marsis_sim.physics.frames import qmul
from marsis_sim.sil.faults import FaultPlan

N = 4000
ALPHA = 1e-4
Z = stats.norm.isf(ALPHA / 2)          # 3.89


def rotation_vector(q_from, q_to) -> np.ndarray:
    """The small rotation vector (body axes) that takes q_from onto q_to."""
    dq = qmul(np.array([-q_from[0], -q_from[1], -q_from[2], q_from[3]]), q_to)
    dq = dq if dq[3] >= 0 else -dq
    s = np.linalg.norm(dq[:3])
    return np.zeros(3) if s == 0 else dq[:3] / s * 2 * np.arctan2(s, dq[3])


def sensed(plan: FaultPlan, n: int = N):
    q0 = np.array([0.01, -0.02, 0.03, 1.0])
    q0 /= np.linalg.norm(q0)
    att, rate = np.zeros((n, 3)), np.zeros((n, 3))
    for k in range(n):
        q, dw = plan.sensed(k, q0, np.zeros(3))
        att[k], rate[k] = rotation_vector(q0, q), dw
    return att, rate


def check_white(x: np.ndarray, sigma: float, mean=np.zeros(3)) -> None:
    """Each column: mean within its standard error, variance within the chi-square bound,
    no correlation at lags 1-5, none across columns."""
    n = x.shape[0]
    m = x.mean(axis=0)
    assert np.all(np.abs(m - mean) <= Z * sigma / np.sqrt(n)), (m, mean)
    var = x.var(axis=0, ddof=1)
    lo, hi = stats.chi2.ppf([ALPHA / 2, 1 - ALPHA / 2], n - 1) / (n - 1)
    assert np.all((lo * sigma**2 <= var) & (var <= hi * sigma**2)), (np.sqrt(var), sigma)
    y = x - m
    for lag in range(1, 6):
        r = np.sum(y[lag:] * y[:-lag], axis=0) / np.sum(y * y, axis=0)
        assert np.all(np.abs(r) <= Z / np.sqrt(n)), (lag, r)
    c = np.corrcoef(y.T)[np.triu_indices(3, 1)]
    assert np.all(np.abs(c) <= Z / np.sqrt(n)), c


def test_attitude_noise_has_the_stated_spread_per_axis_and_no_memory():
    att, rate = sensed(FaultPlan(seed=3, attitude_noise_rad=2e-4))
    check_white(att, 2e-4)
    assert not rate.any()                          # the rate is untouched


def test_rate_noise_has_the_stated_spread_per_axis_and_no_memory():
    att, rate = sensed(FaultPlan(seed=4, rate_noise_rad_s=3e-6))
    check_white(rate, 3e-6)
    assert np.abs(att).max() < 1e-15


def test_a_bias_shifts_the_mean_and_nothing_else():
    bias_att, bias_rate = np.array([1e-3, 0.0, -2e-3]), np.array([0.0, 5e-6, 0.0])
    att, rate = sensed(FaultPlan(seed=5, attitude_noise_rad=1e-4, attitude_bias_rad=bias_att,
                                 rate_noise_rad_s=1e-6, rate_bias_rad_s=bias_rate))
    check_white(att, 1e-4, bias_att)
    check_white(rate, 1e-6, bias_rate)
    exact, exact_rate = sensed(FaultPlan(attitude_bias_rad=bias_att, rate_bias_rad_s=bias_rate), 3)
    np.testing.assert_allclose(exact, np.tile(bias_att, (3, 1)), atol=1e-15)
    np.testing.assert_array_equal(exact_rate, np.tile(bias_rate, (3, 1)))


@pytest.mark.parametrize("p", [0.05, 0.3, 0.7])
def test_the_drop_rate_equals_its_probability_within_the_binomial_bound(p):
    plan = FaultPlan(seed=11, drop_probability=p)
    d = np.array([plan.dropped(k) for k in range(N)])
    lo, hi = stats.binom.interval(1 - ALPHA, N, p)
    assert lo <= d.sum() <= hi, (d.sum(), lo, hi)
    both = np.sum(d[1:] & d[:-1])                  # independent from step to step
    lo2, hi2 = stats.binom.interval(1 - ALPHA, N - 1, p * p)
    assert lo2 <= both <= hi2, (both, lo2, hi2)


def test_drop_probabilities_zero_and_one_are_exact_and_listed_steps_always_drop():
    assert not any(FaultPlan(seed=1, drop_probability=0.0).dropped(k) for k in range(N))
    assert all(FaultPlan(seed=1, drop_probability=1.0).dropped(k) for k in range(N))
    listed = FaultPlan(seed=1, drop_steps=frozenset({3, 7}))
    assert [k for k in range(20) if listed.dropped(k)] == [3, 7]
    hist = {k: [1.0, 2.0, 3.0] for k in range(10)}
    assert listed.command_for(3, hist) == (None, "drop")
    assert listed.command_for(4, hist) == ([1.0, 2.0, 3.0], "")


def test_every_draw_comes_from_the_seed_and_the_step_alone():
    a, b = FaultPlan(seed=7, attitude_noise_rad=1e-4), FaultPlan(seed=7, attitude_noise_rad=1e-4)
    q = np.array([0.0, 0.0, 0.0, 1.0])
    first = [a.sensed(k, q, np.zeros(3))[0] for k in (5, 2, 9)]       # in any order
    again = [b.sensed(k, q, np.zeros(3))[0] for k in (9, 5, 2)]
    np.testing.assert_array_equal(first[0], again[1])
    np.testing.assert_array_equal(first[2], again[0])
    other = FaultPlan(seed=8, attitude_noise_rad=1e-4).sensed(5, q, np.zeros(3))[0]
    assert not np.array_equal(first[0], other)


def test_the_sensed_inertial_attitude_carries_the_same_error_as_the_lvlh_one():
    """The controller's inertial attitude is the orbit frame (known exactly) composed with its
    sensed LVLH attitude: MCI -> LVLH is the truth's, and the error in body axes is the same
    rotation in both (checked with scipy's rotations, not the code's own quaternion product)."""
    from scipy.spatial.transform import Rotation as R
    from marsis_sim.sil.faults import sense_attitude
    rng = np.random.default_rng(5)
    plans = [FaultPlan.from_dict({"seed": s, "sensor": {"attitude_bias_rad": [2e-3, -1e-3, 3e-3],
                                                        "attitude_noise_rad": 1e-3}}) for s in range(6)]
    q_ml = R.random(6, random_state=1)
    q_lb = R.from_rotvec(rng.normal(0, 0.3, (6, 3)))
    q_mb = q_ml * q_lb
    lb, mb = q_lb.as_quat(), q_mb.as_quat()                 # scalar last, as the plant's
    qs_lb, qs_mb, *_ = sense_attitude(plans, 3, lb, mb, np.zeros((6, 3)), np.zeros((6, 3)))
    S_lb, S_mb = R.from_quat(qs_lb), R.from_quat(qs_mb)
    assert np.abs((S_mb * S_lb.inv() * q_ml.inv()).magnitude()).max() < 1e-12     # the orbit frame as it is
    err_lvlh = (q_lb.inv() * S_lb).as_rotvec()
    err_mci = (q_mb.inv() * S_mb).as_rotvec()
    np.testing.assert_allclose(err_mci, err_lvlh, rtol=0, atol=1e-12)
    assert np.abs(err_lvlh).max() > 1e-3                                         # there is an error


def test_two_cases_and_two_dimensions_of_one_dispersion_draw_independently():
    """The fault noise of two cases (their seeds from the campaign's seed and their ids) is
    uncorrelated, and so are the numbers of one dispersion's dimensions (an inertia's three
    scales) across cases: correlation within the bound of independent samples."""
    from marsis_sim.campaign.case import fault_seed
    from marsis_sim.campaign.spec import CampaignSpec
    from conftest import ROOT
    a = sensed(FaultPlan.from_dict({"seed": fault_seed(7, 0), "sensor": {"attitude_noise_rad": 1e-6}}))[0]
    b = sensed(FaultPlan.from_dict({"seed": fault_seed(7, 1), "sensor": {"attitude_noise_rad": 1e-6}}))[0]
    assert fault_seed(7, 0) != fault_seed(7, 1)
    r = [np.corrcoef(a[:, i], b[:, j])[0, 1] for i in range(3) for j in range(3)]
    assert np.all(np.abs(r) <= Z / np.sqrt(N)), r
    spec = CampaignSpec.load(ROOT / "ros_ws" / "campaigns" / "paper_closed_loop.yaml", cases=2000)
    inertia = next(d for d in spec.dispersions if d.name == "bus_inertia")
    dims = [dm for dm in inertia.dims if "scale" in dm]
    assert len(dims) == 3, inertia.dims
    draws = np.array([[spec.draws(c)[dm] for dm in dims] for c in range(2000)])
    c = np.corrcoef(draws.T)[np.triu_indices(3, 1)]
    assert np.all(np.abs(c) <= Z / np.sqrt(2000)), c
    # and each dimension is its law (uniform 0.9-1.1), not a copy of another
    for j in range(3):
        assert stats.kstest(draws[:, j], stats.uniform(0.9, 0.2).cdf).pvalue > ALPHA
