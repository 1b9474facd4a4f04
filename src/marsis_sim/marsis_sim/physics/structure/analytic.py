"""Analytic references for uniform Bernoulli-Euler beams (no ROS, scipy root finding).

Frequencies ``omega_J = lambda_J^2 / L^2 * sqrt(EI / m)`` [rad/s] (paper eq. 1, with
``a_J = lambda_J``), where ``lambda_J`` are the roots of the frequency equations:

* clamped-free: ``1 + cos(l) cosh(l) = 0``
* free-free:    ``1 - cos(l) cosh(l) = 0`` (besides the rigid-body roots at 0)
* pinned root with a rotational spring k, free tip, ``kappa = k L / EI``:
  ``kappa (1 + cos l cosh l) = l (sin l cosh l - cos l sinh l)``
* clamped with a tip mass, ``mu = M_tip / (m L)``:
  ``1 + cos l cosh l + mu l (cos l sinh l - sin l cosh l) = 0``
"""
from __future__ import annotations

import numpy as np
from scipy.optimize import brentq


def _roots(f, n: int, lo: float = 1e-6, step: float = 0.01) -> np.ndarray:
    """The first ``n`` sign changes of ``f`` above ``lo``, refined with brentq to 1e-15."""
    out = []
    a, fa = lo, f(lo)
    while len(out) < n:
        b = a + step
        fb = f(b)
        if np.sign(fa) != np.sign(fb):
            out.append(brentq(f, a, b, xtol=1e-15, rtol=4 * np.finfo(float).eps, maxiter=200))
        a, fa = b, fb
    return np.array(out)


# The equations divided by cosh(l) to stay finite for large l.
def clamped_free(n: int = 4) -> np.ndarray:
    return _roots(lambda l: 1.0 / np.cosh(l) + np.cos(l), n)


def free_free(n: int = 4) -> np.ndarray:
    return _roots(lambda l: 1.0 / np.cosh(l) - np.cos(l), n, lo=0.5)


def spring_root_free(kappa: float, n: int = 4) -> np.ndarray:
    return _roots(lambda l: kappa * (1.0 / np.cosh(l) + np.cos(l))
                  - l * (np.sin(l) - np.cos(l) * np.tanh(l)), n)


def clamped_tip_mass(mu: float, n: int = 4) -> np.ndarray:
    return _roots(lambda l: 1.0 / np.cosh(l) + np.cos(l)
                  + mu * l * (np.cos(l) * np.tanh(l) - np.sin(l)), n)


def frequency_hz(lam: np.ndarray, length_m: float, EI: float, m: float) -> np.ndarray:
    return np.asarray(lam) ** 2 / length_m**2 * np.sqrt(EI / m) / (2 * np.pi)
