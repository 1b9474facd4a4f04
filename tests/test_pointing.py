"""The ECSS-E-ST-60-10C indices on signals whose answers are known in closed form (a sine, a
ramp, white noise of a known spectrum), their statistical interpretations on a synthetic
campaign, and the confidence bound by its coverage over repeated draws."""
import math

import numpy as np
import pytest
from scipy.optimize import brentq
from scipy.stats import binom, norm

from marsis_sim.analysis.pointing import (attitude_error_rad, line_of_sight_rad, magnitude, mpe, pde, rpe)
from marsis_sim.analysis.pointing_stats import (effective_samples, ensemble, mixed, quantile_bound,
                                                samples_needed, temporal)

A, F, H = 2e-5, 0.1, 0.01               # a 0.1 Hz sine of 20 urad, sampled at 100 Hz
T = np.arange(0, 100.0 + H / 2, H)
W = 2 * np.pi * F


def sine(a=A):
    return a * np.sin(W * T)


def test_a_sines_ape_rpe_and_mpe_are_their_closed_forms():
    e = sine()
    # APE, temporal: the fraction of time |A sin| <= x is (2/pi) asin(x/A)
    for p in (0.5, 0.9, 0.997):
        level = temporal(np.abs(e), p, None).level
        assert abs(level / (A * math.sin(p * math.pi / 2)) - 1) < 2e-3, p
    # RPE over a window of n samples: each sample minus its window's mean A sin(wt) D, with D
    # the Dirichlet kernel sin(n w h / 2) / (n sin(w h / 2)): peak A (1 - D); about 1 - sinc
    for window in (0.5, 1.0, 3.0):
        r = rpe(T, e, window)
        n = int(round(window / H)) | 1
        D = math.sin(n * W * H / 2) / (n * math.sin(W * H / 2))
        assert abs(np.abs(r).max() / (A * (1 - D)) - 1) < 1e-6, window
        x = W * n * H / 2                                # the continuous window of n samples' span
        assert abs((1 - D) / (1 - math.sin(x) / x) - 1) < 1e-3
        assert len(r) == len(T) - n + 1
    # a whole period's window removes nothing: its mean is (nearly) zero
    assert abs(np.abs(rpe(T, e, 1 / F)).max() / A - 1) < 1e-3
    m = mpe(T, e, 1.0)
    assert np.abs(m).max() == pytest.approx(A * math.sin(101 * W * H / 2) / (101 * math.sin(W * H / 2)), rel=1e-6)


def test_a_ramps_rpe_is_zero_and_its_pde_the_slope_times_the_separation():
    r = 3e-7
    e = r * T
    assert np.abs(rpe(T, e, 2.0)).max() < 1e-18
    d = pde(T, e, 2.0, 10.0)
    np.testing.assert_allclose(d, r * 10.0, rtol=1e-9)
    assert len(d) == len(T) - 201 + 1 - 1000
    np.testing.assert_allclose(mpe(T, e, 2.0), r * T[100:-100], rtol=1e-9, atol=1e-20)


def test_white_noise_gives_its_spectrums_levels():
    """Gaussian white noise of sigma: the APE's 99.7 % two-sided level 2.9677 sigma, the RPE's
    over n samples sigma sqrt(1 - 1/n), the PDE's between means of n samples sigma sqrt(2/n)."""
    rng = np.random.default_rng(7)
    s = 1e-5
    n = 200_000
    t = np.arange(n) * 0.1
    e = rng.normal(0.0, s, n)
    q = norm.ppf(0.5 + 0.997 / 2)                              # 2.9677
    # the quantile's own sampling spread: sqrt(p (1 - p) / n) / (2 phi(q))
    tol = 4 * math.sqrt(0.997 * 0.003 / n) / (2 * norm.pdf(q))
    assert abs(temporal(np.abs(e), 0.997, None).level / s - q) < tol
    r = rpe(t, e, 1.0)                                         # 11 samples
    assert abs(temporal(np.abs(r), 0.997, None).level / (s * math.sqrt(1 - 1 / 11)) - q) < 1.1 * tol
    d = pde(t, e, 10.0, 100.0)                                 # 101 samples, 1000 apart
    assert abs(d.std() / (s * math.sqrt(2 / 101)) - 1) < 0.03
    assert abs(effective_samples(e) / n - 1) < 0.05            # white: every sample independent


def test_the_effective_samples_of_a_correlated_run():
    """A first-order autoregression of coefficient phi is worth n (1 - phi) / (1 + phi)."""
    rng = np.random.default_rng(3)
    phi, n = 0.9, 100_000
    w = rng.normal(size=n)
    x = np.empty(n)
    x[0] = w[0]
    for k in range(1, n):
        x[k] = phi * x[k - 1] + w[k]
    assert abs(effective_samples(x) / (n * (1 - phi) / (1 + phi)) - 1) < 0.15


def test_the_confidence_bound_covers_the_quantile_as_often_as_it_says():
    """Over 2000 draws of 300 normal samples, the 90 %-confidence bound of the 90 % level of
    |x| lies above the true one (1.6449) in 90 % of the draws or a little more (an order
    statistic's coverage is at least C); the plain quantile only about half of the time."""
    rng = np.random.default_rng(11)
    true = norm.ppf(0.95)
    hits = plain = 0
    for _ in range(2000):
        x = np.abs(rng.normal(size=300))
        hits += quantile_bound(x, 0.9, 0.9)[0] >= true
        plain += quantile_bound(x, 0.9, None)[0] >= true
    cover = hits / 2000
    assert 0.9 - 3 * math.sqrt(0.09 / 2000) < cover < 0.95, cover
    assert 0.4 < plain / 2000 < 0.6


def test_too_few_independent_samples_are_not_evaluable():
    assert samples_needed(0.997, 0.95) == 998
    x = np.linspace(0.0, 1.0, 998)
    assert quantile_bound(x, 0.997, 0.95, independent=998)[0] == 1.0     # the largest sample
    level, why = quantile_bound(x, 0.997, 0.95, independent=997)
    assert level is None and "at least 998" in why
    # a slow signal sampled fast: 10 000 samples, but a correlation time of 100 of them
    rng = np.random.default_rng(5)
    slow = np.repeat(rng.normal(size=100), 100)
    st = temporal(np.abs(slow), 0.997, 0.95)
    assert not st.evaluable and st.independent < 300


def test_the_interpretations_on_a_synthetic_campaign():
    """100 cases, case i a sine of amplitude a_i = (i + 1) / 100 (sampled at its peaks):
    temporal of case i a_i sin(p pi / 2); ensemble at the worst time (a peak) the p-quantile of
    the a_i; mixed the x where the mean of (2/pi) asin(min(x / a_i, 1)) is p; and with 95 %
    confidence, the ensemble's order statistic of binomial rank."""
    a = np.arange(1, 101) / 100.0
    X = a[:, None] * np.sin(W * T)[None, :]
    p = 0.9
    for i in (0, 49, 99):
        assert abs(temporal(np.abs(X[i]), p, None).level / (a[i] * math.sin(p * math.pi / 2)) - 1) < 2e-3
    mag = np.abs(X)
    assert ensemble(mag, p, None).level == pytest.approx(0.90, abs=1e-9)
    x = brentq(lambda v: np.mean(2 / np.pi * np.arcsin(np.minimum(v / a, 1.0))) - p, 1e-6, 1.0)
    assert abs(mixed(list(mag), p, None).level / x - 1) < 3e-3
    r = int(binom.ppf(0.95, 100, p)) + 1
    assert ensemble(mag, p, 0.95).level == pytest.approx(r / 100.0, abs=1e-9)
    assert r / 100.0 > 0.9                                      # the confidence costs a few cases
    assert not ensemble(mag, 0.997, 0.95).evaluable              # 100 cases cannot say 99.7 %


def test_a_campaigns_interpretations_from_its_rows_summaries():
    """What a campaign's rows keep of each case (its maximum, its histogram, its independent
    samples) gives the interpretations: the ensemble of the maxima is the exact ensemble when
    every case peaks at the same instant and above it when they do not; the mixed level from
    the histograms lies within one bin (a factor 1.059) above the exact one, never below, at
    every probability and with or without confidence."""
    from marsis_sim.analysis.pointing_stats import (HIST_EDGES_ARCSEC, ensemble_of_maxima, histogram,
                                                    mixed_from_histograms)
    a = np.arange(1, 101) / 100.0
    mag = np.abs(a[:, None] * np.sin(W * T)[None, :]) * 50.0          # [arcsec]
    for p in (0.9, 0.95):
        for c in (None, 0.95):
            assert ensemble_of_maxima(mag.max(axis=1), p, c).level == pytest.approx(ensemble(mag, p, c).level,
                                                                                     rel=1e-12)
    shifted = np.abs(a[:, None] * np.sin(W * T[None, :] + a[:, None] * 7.0)) * 50.0   # peaks at other times
    assert ensemble_of_maxima(shifted.max(axis=1), 0.9, None).level >= ensemble(shifted, 0.9, None).level
    rng = np.random.default_rng(8)
    runs = [np.abs(rng.normal(scale=s, size=400)) for s in rng.uniform(0.01, 30.0, 60)]    # [arcsec]
    h = [histogram(r) for r in runs]
    assert sum(sum(x["counts"]) for x in h) == 400 * 60
    from marsis_sim.analysis.pointing_stats import effective_samples
    ne = [effective_samples(r) for r in runs]
    for p in (0.5, 0.9, 0.997):
        for c in (None, 0.95):
            exact = mixed(runs, p, c).level
            got = mixed_from_histograms(h, [r.size for r in runs], ne, [r.max() for r in runs], p, c).level
            assert exact <= got <= exact * 10 ** (1 / 40) * (1 + 1e-12), (p, c)
    assert HIST_EDGES_ARCSEC[0] == pytest.approx(1e-4) and HIST_EDGES_ARCSEC[-1] == pytest.approx(1e5)
    few = mixed_from_histograms([histogram(runs[0][:5])], [5], [2.0], [runs[0][:5].max()], 0.997, 0.95)
    assert few.level is None and "cannot bound" in few.detail


def test_attitude_error_and_line_of_sight():
    def q(axis, angle):
        axis = np.asarray(axis, float) / np.linalg.norm(axis)
        return np.concatenate([axis * math.sin(angle / 2), [math.cos(angle / 2)]])
    ident = np.array([0.0, 0.0, 0.0, 1.0])
    e = attitude_error_rad(ident, np.array([q([0, 0, 1], 1e-4), q([1, 1, 0], 0.3), q([0, 1, 0], 3.0)]))
    np.testing.assert_allclose(e[0], [0, 0, 1e-4], atol=1e-18)
    np.testing.assert_allclose(e[1], 0.3 * np.array([1, 1, 0]) / math.sqrt(2), rtol=1e-12)
    np.testing.assert_allclose(e[2], [0, 3.0, 0], rtol=1e-12)
    # relative to a target: the same rotation on both sides is no error
    tgt = q([0.2, -0.5, 1.0], 0.7)
    from marsis_sim.physics.frames import qmul
    np.testing.assert_allclose(attitude_error_rad(tgt, qmul(tgt, q([1, 0, 0], 2e-5)))[0], [2e-5, 0, 0], atol=1e-15)
    # a line of sight: a turn about the boresight moves it not at all, one across it by its angle
    los = line_of_sight_rad(np.array([[0, 0, 5e-5], [3e-5, 4e-5, 0.0]]), [0, 0, 1])
    assert magnitude(los)[0] == pytest.approx(0.0, abs=1e-20)
    assert magnitude(los)[1] == pytest.approx(5e-5, rel=1e-12)


def test_bad_input_is_one_clear_line():
    with pytest.raises(ValueError, match=r"probability = 1.2: allowed a fraction in \(0, 1\)"):
        temporal(sine(), 1.2)
    with pytest.raises(ValueError, match="confidence = 0"):
        quantile_bound(sine(), 0.9, 0)
    with pytest.raises(ValueError, match="evenly spaced"):
        rpe(np.array([0.0, 0.1, 0.3]), np.zeros(3), 0.1)
    with pytest.raises(ValueError, match="window_s = -1"):
        rpe(T, sine(), -1)
    with pytest.raises(ValueError, match="boresight"):
        line_of_sight_rad(np.zeros((1, 3)), [0, 0, 0])


def test_a_runs_indices_from_its_euler_angles():
    """The run-level indices (analysis.pointing_run): the quaternion rebuilt from the published
    Z-X-Y angles is the frames module's; a run of a pitch sine on a 0.1 s grid gives the
    closed-form APE and RPE in arcsec; a run shorter than a window is not evaluable; AKE without
    an estimate is not evaluable, and with one is the estimate's error."""
    from marsis_sim.analysis.metrics import ARCSEC_RAD
    from marsis_sim.analysis.pointing_run import PointingSpec, _q_zxy, evaluate_indices
    from marsis_sim.physics.frames import from_euler_zxy
    eul = np.array([[1e-3, -2e-3, 5e-4], [0.3, 0.2, -0.1]])
    for row, q in zip(eul, _q_zxy(eul)):
        np.testing.assert_allclose(q, from_euler_zxy(*row), atol=1e-15)
    t = np.arange(0, 2000.0 + 0.05, 0.1)
    e = np.zeros((t.size, 3))
    e[:, 1] = 5e-5 * np.sin(2 * np.pi * 0.05 * t)                # pitch: the second Euler angle
    specs = (PointingSpec("APE", "pitch", 0.9, 0.95), PointingSpec("RPE", "pitch", 0.9, 0.95, window_s=1.0),
             PointingSpec("APE", "los", 0.9, 0.95), PointingSpec("AKE", "los"),
             PointingSpec("PDE", "pitch", 0.9, 0.95, window_s=100.0, separation_s=1990.0))
    out = evaluate_indices(t, e, specs, np.array([0.0, 1.0, 0.0]))
    ape = out["APE_pitch"]["level_arcsec"] * ARCSEC_RAD
    assert 5e-5 * math.sin(0.9 * math.pi / 2) <= ape < 5e-5 * 1.01          # the 95 % bound: a little above
    assert out["APE_los"]["level_arcsec"] == pytest.approx(out["APE_pitch"]["level_arcsec"], rel=1e-9)
    n = 11
    D = math.sin(n * 2 * np.pi * 0.05 * 0.1 / 2) / (n * math.sin(2 * np.pi * 0.05 * 0.1 / 2))
    assert out["RPE_1s_pitch"]["level_arcsec"] * ARCSEC_RAD <= 5e-5 * (1 - D) * (1 + 1e-9)
    assert out["RPE_1s_pitch"]["level_arcsec"] * ARCSEC_RAD >= 5e-5 * (1 - D) * math.sin(0.9 * math.pi / 2)
    assert out["AKE_los"]["level_arcsec"] is None and "no on-board estimate" in out["AKE_los"]["detail"]
    assert out["PDE_100s_1990s_pitch"]["level_arcsec"] is None                 # windows beyond the run
    one = evaluate_indices(t[::10], e[::10], (PointingSpec("RPE", "pitch", 0.9, 0.95, window_s=1.0),),
                           np.array([0.0, 1.0, 0.0]))["RPE_1s_pitch"]             # 1 s samples: a 1 s window
    assert one["level_arcsec"] is None and "holds 1 sample(s)" in one["detail"]
    est = e.copy()
    est[:, 0] += 1e-5 + np.random.default_rng(2).normal(0.0, 1e-7, t.size)    # off by 1e-5 rad in roll
    k = evaluate_indices(t, e, (PointingSpec("AKE", "roll", 0.5, 0.95),), np.array([0.0, 1.0, 0.0]), est)
    # (the roll of the estimate against the truth, whose pitch is not zero: still 1e-5 to 0.1 %)
    assert k["AKE_roll"]["level_arcsec"] * ARCSEC_RAD == pytest.approx(1e-5, rel=1e-3)


def test_pointing_requirements_read_and_judge(tmp_path):
    from marsis_sim.analysis.metrics import ARCSEC_RAD as ARCSEC
    from marsis_sim.analysis.run_metrics import RunSeries, analyze
    from marsis_sim.params import ParameterError
    from marsis_sim.sil.requirements import evaluate, load_requirements, thresholds
    req = load_requirements("science_pointing.yaml")
    assert [s.key for s in req["pointing"]] == ["APE_los", "RPE_1s_los", "PDE_10s_60s_los"]
    t = np.arange(0, 300.0 + 0.05, 0.1)
    e = np.zeros((t.size, 3))
    e[:, 0] = 1e-4 * np.sin(2 * np.pi * 1.0 * t + 0.3)          # roll: across the +Y boresight, 1 Hz
    z = np.zeros((t.size, 3))
    s = RunSeries(t, e, ("roll", "pitch", "yaw"), z, z, z.astype(bool), z.astype(bool),
                  run={"planned_duration_s": 300.0, "end": "completed"})
    m = analyze(s, thresholds(req))
    v = {x.requirement: x for x in evaluate(req, m, 10.0)}
    ape = v["APE, line of sight, 99.7 % temporal, 95 % confidence"]
    assert ape.passed and 20.0 < ape.measured < 20.7, ape                # 1e-4 rad = 20.6 arcsec
    rpe_v = v["RPE over 1 s, line of sight, 99.7 % temporal, 95 % confidence"]
    D = math.sin(11 * 2 * np.pi * 0.1 / 2) / (11 * math.sin(2 * np.pi * 0.1 / 2))   # an 11-sample window
    assert not rpe_v.passed and 0.9 < rpe_v.measured / (1e-4 * (1 - D) / ARCSEC) <= 1.0 + 1e-9, rpe_v
    # a slow sine (0.01 Hz: three periods) is worth too few independent samples for 99.7 %
    e[:, 0] = 1e-4 * np.sin(2 * np.pi * 0.01 * t)
    m = analyze(s, thresholds(req))
    slow = {x.requirement: x for x in evaluate(req, m, 10.0)}["APE, line of sight, 99.7 % temporal, 95 % confidence"]
    assert not slow.passed and slow.measured is None and "at least 998 needed" in slow.detail
    assert "m.pointing" not in m and "RPE_1s_los" in m["pointing"]["indices"]
    # the same index at another level beside pointing.yaml's: both measured, each found by its spec
    from marsis_sim.analysis.pointing_run import PointingSpec, lookup
    at99 = PointingSpec("APE", "los", 0.99, 0.95, max_arcsec=30.0)
    req2 = dict(req, pointing=(at99,))
    e[:, 0] = 1e-4 * np.sin(2 * np.pi * 1.0 * t + 0.3)          # the 1 Hz roll again
    m2 = analyze(s, thresholds(req2))
    k99, e99 = lookup(m2["pointing"]["indices"], at99)
    k997, e997 = lookup(m2["pointing"]["indices"], PointingSpec("APE", "los"))
    assert (k99, k997) == ("APE_los_p99_c95", "APE_los") and e99["probability"] == 0.99 and e997["probability"] == 0.997
    v99 = {x.requirement: x for x in evaluate(req2, m2, 10.0)}["APE, line of sight, 99 % temporal, 95 % confidence"]
    assert v99.measured == e99["level_arcsec"] < e997["level_arcsec"]        # a lower level at 99 % than 99.7 %
    for bad, msg in (({"index": "XPE", "axis": "los", "max_arcsec": 1}, "index = 'XPE': allowed APE"),
                     ({"index": "RPE", "axis": "los", "max_arcsec": 1}, "window_s: required for RPE"),
                     ({"index": "APE", "axis": "boresight", "max_arcsec": 1}, "axis = 'boresight'"),
                     ({"index": "APE", "axis": "los", "probability": 1.5, "max_arcsec": 1}, "probability = 1.5"),
                     ({"index": "APE", "axis": "los"}, "max_arcsec: required"),
                     ({"index": "APE", "axis": "los", "windw_s": 1, "max_arcsec": 1}, "did you mean"),
                     ({"index": "APE", "axis": "los", "interpretation": "sometimes", "max_arcsec": 1},
                      r"interpretation = 'sometimes': allowed temporal, ensemble, mixed")):
        f = tmp_path / "r.yaml"
        import yaml
        f.write_text(yaml.safe_dump({"requirements": {"pointing": [bad]}}))
        with pytest.raises(ParameterError, match=msg):
            load_requirements(f)
