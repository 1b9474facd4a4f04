"""The overlapping Allan deviation of a rate sensor's output (IEEE Std 952, NIST SP 1065), with
the equivalent degrees of freedom that bound it (Howe, Allan and Barnes 1981)."""
from __future__ import annotations

import numpy as np


def overlapping_avar(delta_angles: np.ndarray, dt: float, m: np.ndarray) -> np.ndarray:
    """The overlapping Allan variance [rad^2/s^2] of the rate ``delta_angles / dt`` at the
    averaging times ``m dt`` (``m`` whole numbers of samples, each below half the record):
    ``sum (theta[k+2m] - 2 theta[k+m] + theta[k])^2 / (2 tau^2 (n - 2m))`` on the accumulated
    angle ``theta`` (n + 1 values, from 0)."""
    theta = np.concatenate([[0.0], np.cumsum(np.asarray(delta_angles, dtype=float))])
    n = theta.size - 1
    out = []
    for mi in np.asarray(m, dtype=int):
        if not 1 <= mi <= n // 2:
            raise ValueError(f"m = {mi}: allowed 1 to {n // 2} (half of the {n} samples)")
        d = theta[2 * mi:] - 2 * theta[mi:n + 1 - mi] + theta[:n + 1 - 2 * mi]
        out.append(float(np.sum(d * d)) / (2 * (mi * dt) ** 2 * (n + 1 - 2 * mi)))
    return np.array(out)


def edf(n: int, m: int, noise: str) -> float:
    """Equivalent degrees of freedom of the overlapping Allan variance of ``n`` rate samples at
    ``m`` samples' averaging, for white rate noise (``white_fm``: a gyro's angle random walk)
    or a random walk of the rate (``random_walk_fm``: its rate random walk)."""
    N = n + 1                                   # phase (angle) points
    if noise == "white_fm":
        return (3 * (N - 1) / (2 * m) - 2 * (N - 2) / N) * 4 * m * m / (4 * m * m + 5)
    if noise == "random_walk_fm":
        return (N - 2) / m * ((N - 1) ** 2 - 3 * m * (N - 1) + 4 * m * m) / (N - 3) ** 2
    raise ValueError(f"noise = {noise!r}: allowed white_fm, random_walk_fm")


def chi2_bounds(avar: float, dof: float, confidence: float = 0.999) -> tuple[float, float]:
    """The interval of the true Allan variance at ``confidence`` given one estimate with
    ``dof`` degrees of freedom (chi-square)."""
    from scipy.stats import chi2
    a = (1 - confidence) / 2
    return avar * dof / chi2.ppf(1 - a, dof), avar * dof / chi2.ppf(a, dof)
