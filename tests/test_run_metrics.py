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
    assert m["disturbance"] == {"start_s": 5.0, "end_s": 10.0, "peak_nm": 0.33}
    assert m["axes"]["pitch"]["settling_band_s"] == pytest.approx(27.4, abs=1e-9)
    assert m["axes"]["pitch"]["peak_error_arcsec"] == pytest.approx(3.0)
    assert m["axes"]["roll"]["settling_band_s"] == 0.0
    unsettled = analyze(series(np.where(T < 99.95, 0.0, 2.0) * ARCSEC_RAD))   # violated at the end
    assert np.isnan(unsettled["axes"]["pitch"]["settling_band_s"])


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
