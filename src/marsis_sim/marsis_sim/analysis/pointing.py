"""Pointing performance by the error indices of ECSS-E-ST-60-10C (control performance).

The standard's indices, for an error signal ``e(t)`` sampled at times ``t``:

* **APE**, absolute performance error: ``e_P(t)``, the actual attitude against the target
  (commanded) one, :func:`attitude_error_rad`.
* **AKE**, absolute knowledge error: ``e_K(t)``, the known (estimated) attitude against the
  actual one, the same function with the estimate in the target's place.
* **MPE**, mean performance error: the mean of ``e_P`` over a window of length ``dt``.
* **RPE**, relative performance error (the jitter of a window): ``e_P(t)`` minus the mean of
  ``e_P`` over the window of length ``dt`` that contains ``t``; here the window centred on ``t``
  (:func:`rpe`), so that every sample with a whole window about it is one RPE sample.
* **PDE**, performance drift error: the mean over a window at ``t + separation`` minus the
  mean over the window at ``t``, both of length ``dt`` (:func:`pde`).

Each applies per axis (the rotation vector's body components: roll x, yaw y, pitch z, the
project's Z-X-Y convention) or to the line of sight of a stated boresight
(:func:`line_of_sight_rad`: the two components of the error across it, whose norm is the angle
between the actual and the target boresight). The statistical interpretations that turn a
signal into a number live in :mod:`.pointing_stats`. All angles in radians, times in seconds.
"""
from __future__ import annotations

import numpy as np

from ..physics.batch import quat_product
from ..sensors.common import normals

#: a rotation vector's body component of each of the paper's axes (pitch is about z)
AXIS_INDEX = {"roll": 0, "yaw": 1, "pitch": 2}
INDICES = ("APE", "AKE", "MPE", "RPE", "PDE")


def attitude_error_rad(q_lvlh_to_target: np.ndarray, q_lvlh_to_actual: np.ndarray) -> np.ndarray:
    """The rotation vectors [rad] (n, 3) that carry the target frame onto the actual one, in
    target axes: ``q_target_to_actual = conj(q_lvlh_to_target) * q_lvlh_to_actual``, the short
    way (angle <= pi). Scalar-last quaternions, one per row (or one target for all rows)."""
    qa = np.atleast_2d(np.asarray(q_lvlh_to_actual, dtype=float))
    qt = np.broadcast_to(np.atleast_2d(np.asarray(q_lvlh_to_target, dtype=float)), qa.shape)
    qt = qt / np.linalg.norm(qt, axis=-1, keepdims=True)
    d = quat_product(np.column_stack([-qt[:, :3], qt[:, 3]]), qa / np.linalg.norm(qa, axis=-1, keepdims=True))
    d = np.where(d[:, 3:] < 0, -d, d)
    s = np.linalg.norm(d[:, :3], axis=1)
    angle = 2.0 * np.arctan2(s, d[:, 3])
    scale = np.where(s > 1e-300, angle / np.where(s > 1e-300, s, 1.0), 2.0)   # small angles: 2 x vector part
    return d[:, :3] * scale[:, None]


def line_of_sight_rad(error_rad: np.ndarray, boresight_body: np.ndarray) -> np.ndarray:
    """The error across a boresight (n, 2) [rad]: the rotation vector's components along two
    unit vectors perpendicular to ``boresight_body`` (a rotation about the boresight itself
    moves no line of sight). For small errors the norm of a row is the angle between the
    actual and the target boresight."""
    b = np.asarray(boresight_body, dtype=float)
    n = np.linalg.norm(b)
    if b.shape != (3,) or not np.isfinite(n) or n == 0.0:
        raise ValueError(f"boresight = {boresight_body!r}: a non-zero 3-vector")
    u, v = normals(b / n)
    e = np.asarray(error_rad, dtype=float)
    return np.column_stack([e @ u, e @ v])


def _samples(t_s: np.ndarray, window_s: float) -> int:
    """A window's length in samples (odd, so that it can be centred on one)."""
    t = np.asarray(t_s, dtype=float)
    if t.ndim != 1 or t.size < 2:
        raise ValueError("t_s: at least two sample times")
    dt = np.diff(t)
    step = float(np.median(dt))
    if not np.all(np.abs(dt - step) <= 1e-6 * step):
        raise ValueError("t_s: the indices need evenly spaced samples")
    if not window_s > 0:
        raise ValueError(f"window_s = {window_s!r}: allowed > 0")
    n = max(1, int(round(window_s / step)))
    return n if n % 2 else n + 1


def _window_means(e: np.ndarray, n: int) -> np.ndarray:
    """The mean of every run of ``n`` consecutive rows (len - n + 1 of them)."""
    c = np.concatenate([np.zeros((1,) + e.shape[1:]), np.cumsum(e, axis=0)])
    return (c[n:] - c[:-n]) / n


def mpe(t_s, error, window_s: float) -> np.ndarray:
    """MPE: the mean of ``error`` over each window of ``window_s`` (sliding, one per sample with
    a whole window centred on it); rows as ``error``'s."""
    n = _samples(t_s, window_s)
    return _window_means(np.asarray(error, dtype=float), n)


def rpe(t_s, error, window_s: float) -> np.ndarray:
    """RPE: each sample minus the mean over the window of ``window_s`` centred on it (the samples
    with a whole window only: ``len - n + 1`` rows, ``n`` the window's samples)."""
    e = np.asarray(error, dtype=float)
    n = _samples(t_s, window_s)
    if n > e.shape[0]:
        return e[:0]
    h = n // 2
    return e[h:e.shape[0] - h] - _window_means(e, n)


def pde(t_s, error, window_s: float, separation_s: float) -> np.ndarray:
    """PDE: the mean over the window ``separation_s`` later minus the mean over the window at
    each time (windows of ``window_s``; every pair that fits in the run)."""
    e = np.asarray(error, dtype=float)
    n = _samples(t_s, window_s)
    step = float(np.median(np.diff(t_s)))
    if not separation_s > 0:
        raise ValueError(f"separation_s = {separation_s!r}: allowed > 0")
    k = int(round(separation_s / step))
    m = _window_means(e, n) if n <= e.shape[0] else e[:0]
    return m[k:] - m[:m.shape[0] - k] if k < m.shape[0] else m[:0]


def magnitude(x: np.ndarray) -> np.ndarray:
    """What a bound applies to: the absolute value of a per-axis index, the norm of a line of
    sight's two components."""
    x = np.asarray(x, dtype=float)
    return np.abs(x) if x.ndim == 1 else np.linalg.norm(x, axis=-1)
