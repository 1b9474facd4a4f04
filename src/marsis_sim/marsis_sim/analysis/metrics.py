"""Time-domain metrics of an attitude run: peaks, settling, damped-sinusoid fits.

Every function takes sample times ``t`` [s] and a signal ``x`` (numpy arrays) and returns SI
values. Settling times are measured from a given instant (the end of the disturbance) to the
last sample that violates the condition; ``nan`` when the run ends unsettled.
"""
from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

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
    if idx.size == 0 or idx[0] + w > x.size:
        return float("nan")
    from numpy.lib.stride_tricks import sliding_window_view
    win = sliding_window_view(x, w)[idx[0]:]            # every full window from t_from on
    ok = (win.max(axis=1) - win.min(axis=1)) <= p2p
    if not ok[-1]:
        return float("nan")
    bad = np.nonzero(~ok)[0]
    first = 0 if bad.size == 0 else bad[-1] + 1
    return float(t[idx[0] + first] - t_from)


@dataclass(frozen=True)
class DampedSine:
    frequency_hz: float          # the damped frequency, wd / 2 pi
    damping: float
    amplitude: float
    rms_residual: float

    @property
    def natural_frequency_hz(self) -> float:
        """``f / sqrt(1 - zeta^2)``: the pole's |s| / 2 pi (``frequency_hz`` is the damped one)."""
        return float(self.frequency_hz / np.sqrt(max(1 - self.damping**2, 1e-12)))

    @property
    def half_amplitude_s(self) -> float:
        """Time for the envelope to halve, ``ln 2 / (zeta omega_n)`` [s]."""
        wn = 2 * np.pi * self.frequency_hz / np.sqrt(max(1 - self.damping**2, 1e-12))
        rate = self.damping * wn            # (an undamped fit's damping can be subnormal)
        return float(np.log(2) / rate) if rate > 1e-300 else float("inf")


class DampedSineProjection:
    """The variable projection of ``a exp(-zeta wn s) cos(wd s + p) + b + c s`` on samples ``x``
    at ``s`` [s]: for ``p = (frequency [Hz], log damping)`` the linear coefficients are solved
    exactly (:meth:`solve`), leaving the residual :meth:`resid` and its exact Jacobian
    :meth:`jac` (Golub and Pereyra) in two parameters. The basis is kept as rows (two
    oscillating, a constant, a trend) with its Gram matrix, the constant rows' part once."""

    def __init__(self, s: np.ndarray, x: np.ndarray):
        self.s, self.x, self.n = s, x, s.size
        self.B = np.empty((4, s.size))
        self.B[2] = 1.0
        self.B[3] = s
        self.G = np.empty((4, 4))
        self.G[2:, 2:] = self.B[2:] @ self.B[2:].T
        self.Bx = np.empty(4)
        self.Bx[2:] = self.B[2:] @ x
        self._at = None
        self._scale = None                   # the scaled Gram matrix at the filled point
        self._fit = None                     # (point, coefficients, residual) last solved there

    def fill(self, p) -> None:
        """The oscillating rows and the Gram matrix at ``p`` (kept: Levenberg-Marquardt asks
        the Jacobian at the point it just evaluated)."""
        if self._at is not None and self._at[0] == p[0] and self._at[1] == p[1]:
            return
        B, s = self.B, self.s
        f, z = abs(p[0]), np.exp(p[1])
        wd = 2 * np.pi * f
        wn = wd / np.sqrt(max(1 - z * z, 1e-12))
        e = np.exp(-z * wn * s)
        ws = wd * s
        np.multiply(e, np.cos(ws), out=B[0])
        np.multiply(e, np.sin(ws), out=B[1])
        self.G[:2] = B[:2] @ B.T
        self.G[2:, :2] = self.G[:2, 2:].T
        self.Bx[:2] = B[:2] @ self.x
        self._at = (float(p[0]), float(p[1]))
        self._scale = None

    def _scaled(self) -> tuple[np.ndarray, np.ndarray]:
        """The Gram matrix with the rows scaled to one size, and the scales (once per point)."""
        if self._scale is None:
            d = np.sqrt(np.diag(self.G))
            sc = np.where(d == 0, 1.0, d)
            self._scale = (self.G / np.outer(sc, sc), sc)
        return self._scale

    def solve(self) -> np.ndarray:
        """The linear coefficients at the filled point by the normal equations (4 x 4; the rows
        scaled to one size first, so that their conditioning stays that of the basis)."""
        Gs, sc = self._scaled()
        try:
            return np.linalg.solve(Gs, self.Bx / sc) / sc
        except np.linalg.LinAlgError:
            return np.linalg.lstsq(self.B.T, self.x, rcond=None)[0]

    def _solved(self, p) -> tuple[np.ndarray, np.ndarray]:
        """``(coefficients, residual)`` at ``p`` (kept: Levenberg-Marquardt asks the Jacobian
        where it has just evaluated the residual)."""
        self.fill(p)
        if self._fit is None or self._fit[0] != self._at:
            c = self.solve()
            self._fit = (self._at, c, c @ self.B - self.x)
        return self._fit[1], self._fit[2]

    def resid(self, p) -> np.ndarray:
        """The model's residual at ``p`` with its best linear coefficients."""
        return self._solved(p)[1].copy()

    def jac(self, p) -> np.ndarray:
        """``dr/dp = P_perp dB c - pinv(B)^T dB^T r`` (n x 2), ``dB`` nonzero in the two
        oscillating rows only."""
        s, B = self.s, self.B
        f, z = abs(p[0]), np.exp(p[1])
        q = max(1 - z * z, 1e-12)
        c, r = self._solved(p)
        Gs, sc = self._scaled()
        two_pi = 2 * np.pi * (1.0 if p[0] >= 0 else -1.0)
        J = np.empty((self.n, 2))
        for k, (g, w) in enumerate(((-z * two_pi / np.sqrt(q) * s, two_pi * s),        # d/d frequency
                                    (-z * (2 * np.pi * f) * q ** -1.5 * s, None))):     # d/d log damping
            d0 = g * B[0] - (w * B[1] if w is not None else 0.0)
            d1 = g * B[1] + (w * B[0] if w is not None else 0.0)
            v = c[0] * d0 + c[1] * d1
            rhs = B @ v
            rhs[0] += d0 @ r
            rhs[1] += d1 @ r
            J[:, k] = v - (np.linalg.solve(Gs, rhs / sc) / sc) @ B
        return J


def fit_damped_sine(t: np.ndarray, x: np.ndarray, f_guess: float | None = None,
                    screen_r2: float | None = None) -> DampedSine:
    """Least-squares fit of ``a exp(-zeta wn (t-t0)) cos(wd (t-t0) + p) + b + c (t-t0)`` (a
    linear trend for a drifting open-loop angle); ``f_guess`` from the FFT peak if None.

    Variable projection (Golub and Pereyra): for a frequency and a damping the model is linear
    in ``[a cos p, -a sin p, b, c]``, solved exactly; only the frequency and the log of the
    damping are searched (scipy's Levenberg-Marquardt with the projection's exact Jacobian, from
    the FFT's frequency and the best of a grid of dampings). ``screen_r2``: a start that explains less than this share of the signal's
    variance is returned unrefined (a caller that rejects fits below twice that saves the
    search on noise)."""
    from scipy.optimize import least_squares
    t0 = t[0]
    s = t - t0
    y = x - np.polyval(np.polyfit(s, x, 1), s)
    if f_guess is None:
        spec = np.abs(np.fft.rfft(y * np.hanning(y.size)))
        freqs = np.fft.rfftfreq(y.size, s[1] - s[0])
        f_guess = float(freqs[1 + np.argmax(spec[1:])])
    vp = DampedSineProjection(s, x)
    fill, solve, resid, jac = vp.fill, vp.solve, vp.resid, vp.jac

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        starts = [[f_guess, np.log(z0)] for z0 in (0.005, 0.02, 0.05, 0.1, 0.2, 0.4, 0.7)]
        start = min(starts, key=lambda p0: float(np.sum(resid(p0) ** 2)))    # the best of a damping grid
        r0 = resid(start)
        if screen_r2 is not None and 1.0 - float(np.mean(r0 ** 2)) / max(float(np.var(x)), 1e-300) < screen_r2:
            fill(start)
            coef = solve()                   # not refined: it explains too little of the signal to be one
            return DampedSine(abs(float(start[0])), float(np.exp(start[1])), float(np.hypot(coef[0], coef[1])),
                              float(np.sqrt(np.mean(r0 ** 2))))
        try:
            r = least_squares(resid, start, jac=jac, method="lm", x_scale=[max(f_guess, 1e-6), 1.0], max_nfev=400)
        except (ValueError, np.linalg.LinAlgError):
            raise ValueError("the damped-sinusoid fit did not converge") from None
    if not np.all(np.isfinite(r.fun)):
        raise ValueError("the damped-sinusoid fit did not converge")
    p, rms = r.x, float(np.sqrt(np.mean(r.fun ** 2)))
    fill(p)
    coef = solve()
    zeta = float(np.exp(p[1]))
    if not (np.isfinite(zeta) and zeta < 1.0):
        raise ValueError("the damped-sinusoid fit found no oscillation (damping >= 1)")
    return DampedSine(abs(float(p[0])), zeta, float(np.hypot(coef[0], coef[1])), rms)


def fit_damped_sines(t: np.ndarray, x: np.ndarray, guesses: list[tuple[float, float]]) -> list[DampedSine]:
    """Least-squares fit of a sum of damped sinusoids ``sum_i a_i exp(-zeta_i wn_i s) cos(wd_i s
    + p_i) + b + c s`` (``s = t - t0``), one per ``(frequency_hz, damping)`` guess (e.g. from a
    linear model's poles). Variable projection, as :func:`fit_damped_sine`: the amplitudes and
    phases are solved exactly for each set of frequencies and dampings, which scipy's
    least_squares searches (from the guesses). Returns the components, by frequency, each with
    the fit's RMS residual."""
    from scipy.optimize import least_squares
    s = np.asarray(t, dtype=float) - t[0]
    x = np.asarray(x, dtype=float)
    n = len(guesses)

    def basis(p):
        cols = []
        for i in range(n):
            f, z = abs(p[2 * i]), np.exp(p[2 * i + 1])
            wd = 2 * np.pi * f
            wn = wd / np.sqrt(max(1 - z * z, 1e-12))
            e = np.exp(-z * wn * s)
            cols += [e * np.cos(wd * s), e * np.sin(wd * s)]
        return np.column_stack(cols + [np.ones_like(s), s])

    def coef(B):
        scale = np.sqrt(np.einsum("ij,ij->j", B, B))
        scale[scale == 0] = 1.0
        return np.linalg.lstsq(B / scale, x, rcond=None)[0] / scale

    def resid(p):
        B = basis(p)
        return B @ coef(B) - x
    p0 = np.array([v for f, z in guesses for v in (f, np.log(max(z, 1e-6)))])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)
        r = least_squares(resid, p0, method="lm", x_scale=np.array([v for f, _ in guesses for v in (f, 1.0)]),
                          max_nfev=2000)
    c = coef(basis(r.x))
    rms = float(np.sqrt(np.mean(r.fun ** 2)))
    out = [DampedSine(abs(float(r.x[2 * i])), float(np.exp(r.x[2 * i + 1])),
                      float(np.hypot(c[2 * i], c[2 * i + 1])), rms) for i in range(n)]
    return sorted(out, key=lambda d: d.frequency_hz)
