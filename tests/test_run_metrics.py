"""Run metrics on synthetic signals with known answers (issue #8): a noisy damped sinusoid, a
step, saturation events, and the full analysis of a made-up run."""
from __future__ import annotations

import numpy as np
import pytest

from marsis_sim.analysis.metrics import ARCSEC_RAD, fit_damped_sine
from marsis_sim.analysis.run_metrics import RunSeries, Thresholds, analyze, saturation_events

DT = 0.1
T = np.arange(1001) * DT


@pytest.mark.parametrize("f_hz, zeta", [(0.0835, 0.02), (0.0746, 0.05), (0.2, 0.01)])
def test_damped_sine_fit_recovers_frequency_and_damping_within_half_a_percent(f_hz, zeta):
    rng = np.random.default_rng(4)
    wn = 2 * np.pi * f_hz / np.sqrt(1 - zeta**2)
    a = np.deg2rad(0.05)
    x = a * np.exp(-zeta * wn * T) * np.cos(2 * np.pi * f_hz * T + 0.7) + 2e-6 + 1e-8 * T
    x += rng.normal(scale=0.01 * a, size=T.size)                   # 1 % noise
    fit = fit_damped_sine(T, x)
    assert fit.frequency_hz == pytest.approx(f_hz, rel=5e-3)
    assert fit.damping == pytest.approx(zeta, rel=5e-3)
    assert fit.half_amplitude_s == pytest.approx(np.log(2) / (zeta * wn), rel=5e-3)


@pytest.mark.parametrize("p", [(0.08, np.log(0.02)), (0.2, np.log(0.3)), (0.05, np.log(0.9)), (-0.07, np.log(0.1))])
def test_damped_sine_projection_jacobian_is_the_residual_derivative(p):
    """The fit's Jacobian (Golub and Pereyra's, exact) against central differences of its
    residual, on a noisy signal of two modes that no single one matches (the term that
    Kaufman's approximation drops is not small there)."""
    from marsis_sim.analysis.metrics import DampedSineProjection
    rng = np.random.default_rng(11)
    x = (1e-4 * np.exp(-0.01 * T) * np.cos(2 * np.pi * 0.08 * T + 0.3)
         + 4e-5 * np.exp(-0.03 * T) * np.cos(2 * np.pi * 0.095 * T) + rng.normal(scale=1e-5, size=T.size))
    vp = DampedSineProjection(T, x)
    J = vp.jac(np.array(p))
    for k, h in enumerate((1e-6 * abs(p[0]), 1e-6)):
        e = np.zeros(2)
        e[k] = h
        fd = (vp.resid(np.array(p) + e) - vp.resid(np.array(p) - e)) / (2 * h)
        assert np.abs(J[:, k] - fd).max() <= 1e-6 * np.abs(fd).max()


def series(pitch, dist_end_step=100, torque=None, momentum=None):
    n = T.size
    s = RunSeries(T.copy(), np.column_stack([np.zeros(n), pitch, np.zeros(n)]), ("roll", "yaw", "pitch"),
                  np.zeros((n, 3)), np.zeros((n, 3)) if momentum is None else momentum,
                  np.zeros((n, 3), bool) if torque is None else torque, np.zeros((n, 3), bool))
    d = np.zeros((n - 1, 3))
    d[50:dist_end_step, 2] = 0.33
    s.disturbance_t_s, s.disturbance_nm = T[:-1], d
    return s


def test_settling_time_of_a_step_is_exact_to_the_sample():
    """Pitch 3 arcsec until t = 37.3 s, then 0.4 arcsec: settled to 1 arcsec at the first sample
    inside the band, 37.4 s, counted from the disturbance's end at 10.0 s."""
    pitch = np.where(T <= 37.3 + 1e-9, 3.0, 0.4) * ARCSEC_RAD
    m = analyze(series(pitch))
    assert m["disturbance"] == {"start_s": 5.0, "end_s": 10.0, "peak_nm": 0.33, "planned_end_s": None,
                                "recorded_end_s": 10.0}
    assert m["axes"]["pitch"]["settling_band_s"] == 27.4           # an exact decimal, not 27.399999999999995
    assert m["axes"]["pitch"]["peak_error_arcsec"] == pytest.approx(3.0)
    assert m["axes"]["roll"]["settling_band_s"] == 0.0
    unsettled = analyze(series(np.where(T < 99.95, 0.0, 2.0) * ARCSEC_RAD))   # violated at the end
    assert unsettled["axes"]["pitch"]["settling_band_s"] is None
    assert unsettled["not_evaluable"]["axes.pitch.settling_band_s"] == (
        "not settled (|error| <= 1 arcsec) when the run ended, 90 s after the disturbance ended")


def test_peak_to_peak_settling_over_one_period():
    """A 0.1 Hz oscillation whose peak-to-peak halves every 10 s: below 0.002 deg from the first
    window of one period (10 s) that, and every later one, stays below it."""
    p2p0 = np.deg2rad(0.016)
    x = 0.5 * p2p0 * 0.5 ** ((T - 10.0) / 10.0) * np.sin(2 * np.pi * 0.1 * T)
    x[T < 10.0] = 0.0
    m = analyze(series(x), Thresholds(fit_delay_s=0.0))
    s = m["axes"]["pitch"]["settling_p2p_s"]
    # the window of 100 samples from the settling time is inside 0.002 deg, the one a sample earlier not
    i = int(round((10.0 + s) / DT))
    thr = np.deg2rad(0.002)
    assert np.ptp(x[i:i + 100]) <= thr < np.ptp(x[i - 1:i + 99])
    # and the envelope puts it near 30 s: 0.5 p2p0 2^(-(t-10)/10) (2^(1/4) + 2^(-1/4)) = 0.002 deg at t = 40
    assert 26.0 < s < 32.0
    assert m["axes"]["pitch"]["oscillation"]["frequency_hz"] == pytest.approx(0.1, rel=5e-3)
    assert m["axes"]["pitch"]["oscillation"]["damping"] == pytest.approx(
        np.log(2) / 10.0 / (2 * np.pi * 0.1), rel=2e-2)


def test_saturation_events_start_end_and_duration():
    f = np.zeros(T.size, bool)
    f[30:45] = True                  # 3.0 .. 4.4 s, over at 4.5 s
    f[990:] = True                   # still saturated at the end
    ev = saturation_events(T, f, "torque")
    assert ev[0] == {"kind": "torque", "start_s": 3.0, "end_s": 4.5, "duration_s": 1.5, "ongoing": False}
    assert ev[1]["start_s"] == 99.0 and ev[1]["end_s"] == 100.0 and ev[1]["ongoing"]
    assert len(ev) == 2
    tq = np.zeros((T.size, 3), bool)
    tq[:, 2] = f
    m = analyze(series(np.zeros(T.size), torque=tq))
    assert [e["start_s"] for e in m["wheels"]["pitch"]["saturation_events"]] == [3.0, 99.0]
    assert m["wheels"]["roll"]["saturation_events"] == []


def test_wheel_momentum_change_and_booms():
    h = np.zeros((T.size, 3))
    h[:, 2] = 0.2 + 0.9 * np.sin(T / 20)
    s = series(np.zeros(T.size), momentum=h)
    s.boom_names = ("a", "b")
    tips = np.zeros((T.size, 2, 3))
    tips[500, 0] = [0.03, 0.04, 0.0]
    s.tip_deflection_body_m = tips
    m = analyze(s)
    assert m["wheels"]["pitch"]["momentum_change_nms"] == pytest.approx(0.9)     # sin reaches 1 at t = 31.4 s
    assert m["wheels"]["pitch"]["peak_momentum_nms"] == pytest.approx(1.1, abs=1e-3)
    assert m["booms"] == {"a": {"peak_tip_deflection_m": pytest.approx(0.05)}, "b": {"peak_tip_deflection_m": 0.0}}


# ---- metrics the run cannot support are not evaluable ------------------------------------

def planned(s, start=5.0, end=10.0, duration=100.0, end_how="completed"):
    s.run = {"planned_duration_s": duration, "step_s": DT, "planned_steps": int(round(duration / DT)),
             "disturbance": {"start_s": start, "end_s": end}, "end": end_how, "end_detail": ""}
    return s


def cut(s, t_end):
    """The series as a run that ended at ``t_end``."""
    n = int(round(t_end / DT)) + 1
    s.t_s, s.euler_rad = s.t_s[:n], s.euler_rad[:n]
    for f in ("wheel_speed_rad_s", "wheel_momentum_nms", "torque_saturated", "momentum_saturated"):
        setattr(s, f, getattr(s, f)[:n])
    s.disturbance_t_s, s.disturbance_nm = s.disturbance_t_s[:n - 1], s.disturbance_nm[:n - 1]
    if s.tip_deflection_body_m.size:
        s.tip_deflection_body_m = s.tip_deflection_body_m[:n]
    return s


def with_booms(s):
    s.boom_names, s.tip_deflection_body_m = ("dipole",), np.zeros((s.t_s.size, 1, 3))
    return s


RESPONSE = ["axes.pitch.peak_error_deg", "axes.pitch.settling_band_s", "axes.pitch.settling_p2p_s",
            "axes.pitch.oscillation", "wheels.pitch.peak_momentum_nms", "wheels.pitch.saturation_events"]


@pytest.mark.parametrize("t_end, plan, reason", [
    # the paper's doublet is planned 10-22 s: a 20 s run is over before it
    (20.0, True, "the run ended at 20 s, before the disturbance ended at 22 s"),
    # stopped at 0.5 s, before the disturbance even starts (the recorded torque is all zero)
    (0.5, True, "the run ended at 0.5 s, before the disturbance ended at 22 s"),
    # a bag without a run record: the recorded torque still acts at the last sample
    (20.0, False, "the disturbance was still acting when the run ended at 20 s"),
])
def test_a_run_that_ends_before_the_disturbance_does_evaluates_none_of_its_response(t_end, plan, reason):
    """Was: settling 0.00 s and every requirement PASS on a run stopped before the doublet's end."""
    pitch = np.deg2rad(0.1) * np.sin(2 * np.pi * 0.05 * T)
    s = series(pitch, dist_end_step=220)
    s.disturbance_nm[:100] = 0.0                     # the doublet from 10 s on
    s = cut(planned(s, 10.0, 22.0) if plan else s, t_end)
    m = analyze(s)
    for path in RESPONSE:
        group, name, key = path.split(".")
        assert m[group][name][key] is None, path
        assert m["not_evaluable"][path] == reason, path


def test_a_settling_time_needs_the_signal_to_stay_settled_before_the_run_ends():
    """In the band from 98 s on, at the end of a 100 s run: settled only 2 s, not a settling time."""
    pitch = np.where(T < 98.0 - 1e-9, 3.0, 0.4) * ARCSEC_RAD
    m = analyze(series(pitch))
    assert m["axes"]["pitch"]["settling_band_s"] is None
    assert m["not_evaluable"]["axes.pitch.settling_band_s"].startswith(
        "settled (|error| <= 1 arcsec) only 2 s before the run ended (it must hold 10 s")
    held = analyze(series(np.where(T < 80.0 - 1e-9, 3.0, 0.4) * ARCSEC_RAD))      # held 20 s
    assert held["axes"]["pitch"]["settling_band_s"] == 70.0


@pytest.mark.parametrize("t_end, reason", [
    (21.0, "holds 1 s and 11 samples (min_fit_window_s = 20 s, at least 20 samples)"),   # 10 s after 10 s
    (35.0, "holds 15 s and 151 samples"),
])
def test_the_oscillation_fit_needs_a_window_long_enough(t_end, reason):
    f, zeta = 0.05, 0.05
    wn = 2 * np.pi * f / np.sqrt(1 - zeta**2)
    x = np.deg2rad(0.05) * np.exp(-zeta * wn * T) * np.cos(2 * np.pi * f * T)
    m = analyze(cut(series(x), t_end))
    assert m["axes"]["pitch"]["oscillation"] is None
    assert reason in m["not_evaluable"]["axes.pitch.oscillation"]


def test_a_fit_of_less_than_one_and_a_half_periods_is_not_evaluable():
    """A 0.02 Hz oscillation (50 s period) seen for 25 s: half a period, not a frequency."""
    x = np.deg2rad(0.05) * np.cos(2 * np.pi * 0.02 * T)
    m = analyze(cut(series(x), 45.0), Thresholds(fit_delay_s=10.0))
    assert m["axes"]["pitch"]["oscillation"] is None
    assert "periods of the" in m["not_evaluable"]["axes.pitch.oscillation"]


@pytest.mark.parametrize("n", [1, 2, 3])
def test_a_run_of_zero_one_or_two_steps_is_analysed_not_crashed(n):
    """Was: IndexError at metrics.py:34 (a controller that sends NaN at step 0)."""
    s = cut(planned(series(np.zeros(T.size)), end_how="node_failed"), (n - 1) * DT)
    s.events = [{"step": 0, "t_s": 0.0, "severity": "error", "source": "plant", "code": "invalid_command",
                 "text": "/marsis/wheel_cmd step 0: motor_torque_nm is not finite: [nan, 0.0, 0.0]"}]
    from marsis_sim.sil.requirements import evaluate, load_requirements, thresholds
    m = analyze(s, thresholds(load_requirements()))
    assert m["steps"] == n - 1
    v = {x.requirement: x for x in evaluate(load_requirements(), m, 10.0)}
    assert not v["commands valid (none rejected by the plant)"].passed
    assert "[nan, 0.0, 0.0]" in v["commands valid (none rejected by the plant)"].detail
    assert not any(x.passed for x in v.values() if x.requirement.startswith("peak pointing"))
    assert not v["run completed as planned"].passed


def test_every_requirement_on_a_metric_that_is_not_evaluable_fails_saying_why():
    from marsis_sim.sil.requirements import evaluate, load_requirements, thresholds
    req = load_requirements()
    s = with_booms(series(np.deg2rad(0.1) * np.sin(2 * np.pi * 0.05 * T), dist_end_step=220))
    s.disturbance_nm[:100] = 0.0
    m = analyze(cut(planned(s, 10.0, 22.0, duration=20.0), 20.0), thresholds(req))
    v = evaluate(req, m, 10.0)
    judged = [x for x in v if x.requirement not in ("run completed as planned",
                                                    "commands valid (none rejected by the plant)")]
    assert len(judged) == 9 and not any(x.passed for x in judged)
    for x in judged:
        assert x.measured is None
        assert x.detail == "not evaluable: the run ended at 20 s, before the disturbance ended at 22 s", x
        assert "measured not evaluable" in " ".join(x.line().split())
    assert [x.passed for x in v[-2:]] == [True, True]      # it completed as planned, 20 s; no bad command


@pytest.mark.parametrize("how", ["interrupted", "node_failed", "timed_out", "disk_full", "unknown"])
def test_a_run_that_did_not_complete_fails_its_verdict(how):
    from marsis_sim.sil.requirements import completed_verdict
    s = planned(series(np.zeros(T.size)), duration=600.0, end_how=how)
    s.run["end_detail"] = "interrupted by SIGINT"
    v = completed_verdict(analyze(s))
    assert not v.passed and v.detail == f"{how.replace('_', ' ')}: interrupted by SIGINT; 100 of 600 s"
    ok = completed_verdict(analyze(planned(series(np.zeros(T.size)))))
    assert ok.passed and ok.detail == "100 of 100 s"
    short = completed_verdict(analyze(cut(planned(series(np.zeros(T.size))), 50.0)))   # "completed", half a bag
    assert not short.passed and short.detail == "the bag holds 50 of 100 s"


def test_the_settling_requirement_names_its_definition_and_uses_the_same_metric_as_analyze(tmp_path):
    """One definition per name: a band about zero (band_deg) or peak to peak over a period
    (peak_to_peak_deg), the same numbers `marsis analyze --requirements` shows."""
    from marsis_sim.params import ParameterError
    from marsis_sim.sil.requirements import evaluate, load_requirements, thresholds
    x = 0.5 * np.deg2rad(0.016) * 0.5 ** ((T - 10.0) / 10.0) * np.sin(2 * np.pi * 0.1 * T)
    x[T < 10.0] = 0.0
    for key, metric, name in (("band_deg", "settling_band_s", "settling of pitch into +/-0.002 deg about zero"),
                              ("peak_to_peak_deg", "settling_p2p_s", "settling of pitch to 0.002 deg peak to peak")):
        f = tmp_path / f"{key}.yaml"
        f.write_text(f"requirements:\n  settling: {{axis: pitch, {key}: 0.002, max_s: 60}}\n")
        req = load_requirements(f)
        m = analyze(series(x), thresholds(req))
        v = next(v for v in evaluate(req, m, 10.0) if v.requirement.startswith("settling"))
        assert v.requirement == name and v.measured == m["axes"]["pitch"][metric] and v.passed
    band, p2p = (analyze(series(x), thresholds(load_requirements(tmp_path / f"{k}.yaml")))["axes"]["pitch"]
                 for k in ("band_deg", "peak_to_peak_deg"))
    assert band["settling_band_s"] < p2p["settling_p2p_s"]          # two definitions, two numbers, two names
    both = tmp_path / "both.yaml"
    both.write_text("requirements:\n  settling: {axis: pitch, band_deg: 0.002, peak_to_peak_deg: 0.002, max_s: 60}\n")
    with pytest.raises(ParameterError, match="give one of band_deg or peak_to_peak_deg"):
        load_requirements(both)


def test_times_are_exact_decimals_in_the_metrics_json():
    """Was: 0.10000000000000142 and 0.30000000000000004 in the JSON and CSV."""
    import json
    from marsis_sim.simulate import Trajectory
    from marsis_sim.analysis.run_metrics import series_from_trajectory
    n = 31
    t = np.cumsum(np.full(n, 0.1)) - 0.1                            # 0.1 + 0.1 + 0.1 = 0.30000000000000004
    z = np.zeros((n, 3))
    tr = Trajectory(t, z, z, z, z, np.zeros((n, 0, 3)), np.zeros((n, 0)), np.zeros((n - 1, 3)),
                    np.zeros((n, 3), bool), np.zeros((n, 3), bool))
    s = series_from_trajectory(tr, ("roll", "yaw", "pitch"))
    assert [repr(float(x)) for x in s.t_s[:4]] == ["0.0", "0.1", "0.2", "0.3"]
    text = json.dumps(analyze(s), default=str)
    assert "0000000" not in text and "9999999" not in text


def test_a_peak_is_the_largest_excursion_whichever_its_sign():
    """Pitch swings to -0.5 deg and only +0.1 deg, a wheel's momentum to -0.7 N m s and +0.2,
    a tip to -0.06 m along z: each peak is the negative excursion's size (a peak taken as the
    signal's max would say 0.1, 0.2 and 0.0)."""
    pitch = np.deg2rad(np.where(T < 30, -0.5 * np.sin(np.pi * T / 30), 0.1 * np.sin(np.pi * (T - 30) / 70)))
    h = np.zeros((T.size, 3))
    h[:, 1] = np.where(T < 50, -0.7 * np.sin(np.pi * T / 50), 0.2 * np.sin(np.pi * (T - 50) / 50))
    s = series(pitch, momentum=h)
    s.boom_names = ("a",)
    tips = np.zeros((T.size, 1, 3))
    tips[200, 0, 2] = -0.06
    tips[300, 0, 2] = 0.01
    s.tip_deflection_body_m = tips
    m = analyze(s)
    assert m["axes"]["pitch"]["peak_error_deg"] == pytest.approx(0.5, rel=1e-4)
    assert m["axes"]["pitch"]["peak_error_arcsec"] == pytest.approx(1800.0, rel=1e-4)
    assert m["wheels"]["yaw"]["peak_momentum_nms"] == pytest.approx(0.7, rel=1e-4)
    assert m["booms"]["a"]["peak_tip_deflection_m"] == pytest.approx(0.06)
