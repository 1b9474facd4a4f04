"""The compiled ETDRK4 step (``_etdrk4.c``) beside its Python reference.

:meth:`.dynamics.FlexibleSpacecraft.step` with :meth:`PlantModel.external_torque
<marsis_sim.physics.plant_model.PlantModel.external_torque>` as its torque is the reference
and the documentation; the C extension does the same arithmetic in the same order (the
Kepler solve, the gravity gradient, the four stages and the two matrix products) in one
call, about five times faster (issue #6: the in-process speed; ``make bench`` prints both).
They agree to round-off (``tests/test_kernel.py``).

It is used when it was built (``colcon build`` compiles it; a machine without a C compiler
gets the Python step, and says so in the plant's log line) and the external torque is one it
computes: the held disturbance and the gravity gradient. Solar pressure, or any other
torque, keeps the Python step. ``MARSIS_KERNEL=python`` forces the reference.
"""
from __future__ import annotations

import os

import numpy as np

try:
    from . import _etdrk4
except ImportError:          # not built (no compiler, or the source tree on PYTHONPATH)
    _etdrk4 = None


def available() -> bool:
    """The compiled step is built and not turned off by ``MARSIS_KERNEL=python``."""
    return _etdrk4 is not None and os.environ.get("MARSIS_KERNEL", "c") != "python"


def name() -> str:
    return "c" if available() else "python"


def orbit_constants(orbit, J_rows, gravity_gradient: bool) -> np.ndarray:
    """The ``orb`` vector of ``_etdrk4.step``: gravity gradient on, mu, the vehicle inertia
    [kg m^2, body, row-major], and the Kepler orbit's a, e, n, t_periapsis and the first two
    columns of its MCI-from-perifocal matrix."""
    C = orbit._C_rows
    return np.array([1.0 if gravity_gradient else 0.0, orbit.p.mu_m3_s2,
                     *[float(v) for row in J_rows for v in row],
                     float(orbit.a), float(orbit.e), float(orbit.n), float(orbit.p.t_periapsis_s),
                     C[0][0], C[0][1], C[1][0], C[1][1], C[2][0], C[2][1]], dtype=float)


class CompiledStep:
    """``step(x, t, u, tau) -> x+`` for one step length: the stage matrices of ``sc.etd(h)``
    laid out for the C code once."""

    def __init__(self, sc, h: float, orb: np.ndarray):
        s = sc.etd(h)
        self.h = h
        self.S = np.ascontiguousarray(s.S, dtype=float)
        self.EPT = np.ascontiguousarray(s.EP.T, dtype=float)
        self.RQ = np.ascontiguousarray(s.RQ, dtype=float)
        self.RE2Q = np.ascontiguousarray(s.RE2Q, dtype=float)
        self.A = np.ascontiguousarray(sc.A, dtype=float)
        self.orb = np.ascontiguousarray(orb, dtype=float)
        self._call = _etdrk4.step

    def __call__(self, x: np.ndarray, t: float, u: np.ndarray, tau: np.ndarray) -> np.ndarray:
        out = np.empty_like(x)
        self._call(self.S, self.EPT, self.RQ, self.RE2Q, self.A, x, u, out, t, self.h, self.orb, tau)
        return out
