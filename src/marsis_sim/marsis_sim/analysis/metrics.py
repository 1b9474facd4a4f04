"""Time-domain metrics of an attitude run: peaks, settling, damped-sinusoid fits.

Every function takes sample times ``t`` [s] and a signal ``x`` (numpy arrays) and returns SI
values. Settling times are measured from a given instant (the end of the disturbance) to the
last sample that violates the condition; ``nan`` when the run ends unsettled.
"""
from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
from scipy.optimize import OptimizeWarning, curve_fit

ARCSEC_RAD = np.deg2rad(1.0 / 3600.0)


def settling_time(t: np.ndarray, x: np.ndarray, t_from: float, band: float, center: float | None = None) -> float:
    """Time after ``t_from`` [s] from which ``|x - center| <= band`` holds to the end of the
    run (``center`` defaults to the last sample); ``nan`` if it is violated at the end."""
    c = x[-1] if center is None else center
    after = t >= t_from
    bad = np.nonzero(after & (np.abs(x - c) > band))[0]
    if bad.size == 0:
        return 0.0
    if bad[-1] == t.size - 1:
        return float("nan")
    return float(t[bad[-1] + 1] - t_from)


def settling_time_p2p(t: np.ndarray, x: np.ndarray, t_from: float, p2p: float, window_s: float) -> float:
    """Time after ``t_from`` from which the peak-to-peak of ``x`` over every window of
    ``window_s`` (one period of the oscillation) stays below ``p2p``; ``nan`` if never."""
    dt = t[1] - t[0]
    w = max(int(round(window_s / dt)), 2)
    idx = np.nonzero(t >= t_from)[0]
    ok_from = None
    for i in idx:
        seg = x[i:i + w]
        if seg.size < w:
            break
        if seg.max() - seg.min() <= p2p:
            ok_from = i if ok_from is None else ok_from
        else:
            ok_from = None
    return float("nan") if ok_from is None else float(t[ok_from] - t_from)


@dataclass(frozen=True)
class DampedSine:
    frequency_hz: float
    damping: float
    amplitude: float
    rms_residual: float

    @property
    def half_amplitude_s(self) -> float:
        """Time for the envelope to halve, ``ln 2 / (zeta omega_n)`` [s]."""
        wn = 2 * np.pi * self.frequency_hz / np.sqrt(max(1 - self.damping**2, 1e-12))
        return float(np.log(2) / (self.damping * wn)) if self.damping > 0 else float("inf")


def fit_damped_sine(t: np.ndarray, x: np.ndarray, f_guess: float | None = None) -> DampedSine:
    """Least-squares fit of ``a exp(-zeta wn (t-t0)) cos(wd (t-t0) + p) + b + c (t-t0)`` (a
    linear trend for a drifting open-loop angle); ``f_guess`` from the FFT peak if None."""
    t0 = t[0]
    s = t - t0
    y = x - np.polyval(np.polyfit(s, x, 1), s)
    if f_guess is None:
        spec = np.abs(np.fft.rfft(y * np.hanning(y.size)))
        freqs = np.fft.rfftfreq(y.size, s[1] - s[0])
        f_guess = float(freqs[1 + np.argmax(spec[1:])])
    amp = float(np.max(np.abs(y))) or 1.0

    def model(s, a, lnz, f, ph, b, c):
        z = np.exp(lnz)
        wd = 2 * np.pi * f
        wn = wd / np.sqrt(max(1 - z * z, 1e-12))
        return a * np.exp(-z * wn * s) * np.cos(wd * s + ph) + b + c * s

    best = None
    for ph in (0.0, np.pi / 2, np.pi, 3 * np.pi / 2):
        try:
            with warnings.catch_warnings():     # an ill-conditioned covariance is not our concern
                warnings.simplefilter("ignore", OptimizeWarning)
                p, _ = curve_fit(model, s, x, p0=[amp, np.log(0.05), f_guess, ph, x.mean(), 0.0],
                                 maxfev=20000)
        except RuntimeError:
            continue
        r = float(np.sqrt(np.mean((model(s, *p) - x) ** 2)))
        if best is None or r < best[1]:
            best = (p, r)
    if best is None:
        raise ValueError("the damped-sinusoid fit did not converge")
    p, r = best
    return DampedSine(abs(float(p[2])), float(np.exp(p[1])), abs(float(p[0])), r)
