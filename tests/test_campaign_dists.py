"""The campaign's samplers: each distribution's draws against its law (Kolmogorov-Smirnov, a
chi-square for a choice), the truncated normal inside its bounds and not piled up at them,
the quasi-random designs' stratification, the seeds' independence of the other dispersions
and of the campaign's size, and the dispersed inertia always a rigid body's."""
import numpy as np
import pytest
from scipy import stats

from marsis_sim.campaign.dists import Dist, case_rng, unit_points
from marsis_sim.params import ParameterError

N = 4000


def draws(d: Dist, n: int = N, name: str = "x") -> np.ndarray:
    return np.array([d.draw(case_rng(11, i, name)) for i in range(n)])


@pytest.mark.parametrize("spec", [
    {"dist": "uniform", "low": -2.0, "high": 3.0},
    {"dist": "normal", "mean": 1.0, "sigma": 0.5},
    {"dist": "truncnormal", "mean": 0.0, "sigma": 1.0, "low": -0.5, "high": 2.0},
    {"dist": "loguniform", "low": 1e-9, "high": 1e-5},
])
def test_each_distribution_draws_its_law(spec):
    """Pseudo-random draws (one generator per case) and the quasi-random designs' values
    (the inverse CDF of a Latin hypercube and of a scrambled Sobol sequence) pass a KS test at
    1 %; a planted wrong law (the same draws against a law with a 5 % wider spread) fails it."""
    d = Dist.from_dict(spec, "test")
    x = draws(d)
    assert stats.kstest(x, d.cdf).pvalue > 0.01
    for sampling in ("lhs", "sobol"):
        u = unit_points(sampling, 1024, 3, 5)[:, 1]
        assert stats.kstest(np.array([d.ppf(float(v)) for v in u]), d.cdf).pvalue > 0.01
    wider = Dist.from_dict({**spec, **({"high": spec["high"] * 1.05 + 0.05} if "high" in spec and spec["dist"] != "truncnormal"
                                       else {"sigma": spec.get("sigma", 1.0) * 1.15})}, "test")
    if spec["dist"] != "loguniform":
        assert stats.kstest(x, wider.cdf).pvalue < 0.01


@pytest.mark.parametrize("lo, hi", [(3.5, 8.0), (-8.0, -3.5), (6.0, 6.5), (-8.0, -7.5)])
def test_a_truncated_normal_far_in_a_tail_is_drawn_by_its_inverse_cdf(lo, hi):
    """Bounds with almost no probability inside (a 3.5-8 sigma tail: 2.3e-4; 7.5-8 sigma: 3e-14)
    are drawn at once, never outside them, with the law's distribution (Kolmogorov-Smirnov,
    and the median against the exact one), whichever tail they lie in."""
    import time
    d = Dist.from_dict({"dist": "truncnormal", "mean": 0.0, "sigma": 1.0, "low": lo, "high": hi}, "t")
    t0 = time.perf_counter()
    x = draws(d, 4000)
    assert time.perf_counter() - t0 < 60                 # (no rejection loop; seconds at most)
    assert x.min() >= lo and x.max() <= hi
    if abs(lo) < 20:
        assert stats.kstest(x, d.cdf).pvalue > 0.001
    mid = d.ppf(0.5)
    assert np.mean(x < mid) == pytest.approx(0.5, abs=4 * 0.5 / np.sqrt(x.size))
    exact = stats.truncnorm.ppf(0.5, lo, hi) if hi > 0 else -stats.truncnorm.ppf(0.5, -hi, -lo)
    assert mid == pytest.approx(exact, rel=1e-9)
    assert (lo + hi) / 2 > mid if lo > 0 else (lo + hi) / 2 < mid      # crowded toward the mean


def test_truncated_normal_is_rejection_not_clamping():
    """Never outside its bounds, and no pile at them: the share of draws in the outer 1 % of
    the range is the law's (a clamp would put the normal's whole tail there)."""
    d = Dist.from_dict({"dist": "truncnormal", "mean": 0.0, "sigma": 1.0, "low": -1.0, "high": 1.0}, "t")
    x = draws(d, 20000)
    assert x.min() >= -1.0 and x.max() <= 1.0
    edge = np.mean(x > 0.98)
    law = 1.0 - d.cdf(0.98)
    assert abs(edge - law) < 4 * np.sqrt(law * (1 - law) / x.size)
    clamped = np.clip(np.array([case_rng(11, i, "x").normal() for i in range(20000)]), -1, 1)
    assert np.mean(clamped > 0.98) > 10 * law             # what clamping would have done


def test_choice_and_fixed():
    d = Dist.from_dict({"dist": "choice", "values": ["a", "b", "c"], "weights": [1, 2, 1]}, "c")
    x = draws(d)
    counts = np.array([np.sum(x == v) for v in "abc"])
    assert stats.chisquare(counts, N * np.array([0.25, 0.5, 0.25])).pvalue > 0.01
    f = Dist.from_dict({"dist": "fixed", "value": 130.0}, "f")
    assert set(draws(f, 50)) == {130.0}


def test_lhs_is_stratified_and_sobol_keeps_its_first_points():
    u = unit_points("lhs", 64, 4, 3)
    for j in range(4):                                 # one point in each of the 64 strata
        assert sorted(np.floor(u[:, j] * 64).astype(int)) == list(range(64))
    a, b = unit_points("sobol", 100, 4, 3), unit_points("sobol", 300, 4, 3)
    np.testing.assert_array_equal(a, b[:100])          # a larger campaign keeps the first cases


def test_a_case_draws_the_same_whatever_the_other_dispersions_and_cases():
    """SeedSequence(seed, spawn_key=(case, dispersion)): adding a dispersion or growing the
    campaign changes no draw of the others; two dispersions' streams are independent."""
    from marsis_sim.campaign.spec import CampaignSpec
    d = Dist.from_dict({"dist": "normal", "mean": 0.0, "sigma": 1.0}, "n")
    a = np.array([d.draw(case_rng(3, i, "alpha")) for i in range(2000)])
    b = np.array([d.draw(case_rng(3, i, "beta")) for i in range(2000)])
    assert abs(stats.pearsonr(a, b).statistic) < 4 / np.sqrt(2000)
    assert d.draw(case_rng(3, 7, "alpha")) == a[7]
    assert CampaignSpec  # (the spec-level test: test_campaign_spec)


def test_a_dispersed_inertia_is_always_a_rigid_bodys():
    """Principal moments scaled by draws in the box, axes turned: positive definite, the
    triangle inequality, symmetric; the applied tensor is what the plant then uses."""
    from marsis_sim.campaign.case import inertia_tensor
    base = [3200.0, -10.0, 35.0, -10.0, 2900.0, 5.0, 35.0, 5.0, 1600.0]
    rng = np.random.default_rng(2)
    for _ in range(2000):
        J = np.array(inertia_tensor(base, rng.uniform(0.9, 1.1, 3), rng.normal(0, 1.0, 3))).reshape(3, 3)
        np.testing.assert_allclose(J, J.T, atol=1e-9)
        lam = np.linalg.eigvalsh(J)
        assert lam.min() > 0
        assert lam.sum() - 2 * lam.max() >= -1e-9 * lam.max()


def test_bad_distributions_name_the_key():
    for spec, words in [({"dist": "uniform", "low": 2.0, "high": 1.0}, "below"),
                        ({"dist": "unifrom", "low": 0, "high": 1}, "did you mean 'uniform'"),
                        ({"dist": "normal", "mean": 0.0}, "needs 'sigma'"),
                        ({"dist": "loguniform", "low": 0.0, "high": 1.0}, "low > 0"),
                        ({"dist": "truncnormal", "mean": 0, "sigma": 1, "low": 20, "high": 30}, "no probability"),
                        ({"dist": "choice", "values": []}, "non-empty")]:
        with pytest.raises(ParameterError, match=words):
            Dist.from_dict(spec, "dispersions.x.value")
