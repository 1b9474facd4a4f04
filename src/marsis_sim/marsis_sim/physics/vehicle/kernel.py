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
import weakref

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
    [kg m^2, body, row-major], and the Kepler orbit's a, e, n, t_periapsis, the first two
    columns of its MCI-from-perifocal matrix, its specific angular momentum and the quaternion
    its LVLH frame starts from (``KeplerOrbit._q_pqw``)."""
    C = orbit._C_rows
    return np.array([1.0 if gravity_gradient else 0.0, orbit.p.mu_m3_s2,
                     *[float(v) for row in J_rows for v in row],
                     float(orbit.a), float(orbit.e), float(orbit.n), float(orbit.p.t_periapsis_s),
                     C[0][0], C[0][1], C[1][0], C[1][1], C[2][0], C[2][1], float(orbit.h), *orbit._q_pqw],
                    dtype=float)


_layouts: dict = {}          # id of a live model -> {h: its layout}


def _layout(sc, h: float) -> tuple:
    """The stage matrices of ``sc.etd(h)`` laid out for the C code, once per model and step
    (plants that share a model share them)."""
    per = _layouts.get(id(sc))
    if per is None:
        per = _layouts[id(sc)] = {}
        weakref.finalize(sc, _layouts.pop, id(sc), None)
    if h not in per:
        s = sc.etd(h)
        per[h] = tuple(np.ascontiguousarray(a, dtype=float) for a in (s.S.T, s.EP.T, s.RQ, s.RE2Q, sc.A))
    return per[h]


class CompiledStep:
    """``step(x, t, u, tau) -> x+`` for one step length: the stage matrices of ``sc.etd(h)``
    laid out for the C code once."""

    def __init__(self, sc, h: float, orb: np.ndarray):
        self.h = h
        self.S, self.EPT, self.RQ, self.RE2Q, self.A = _layout(sc, h)
        self.orb = np.ascontiguousarray(orb, dtype=float)
        self._call = _etdrk4.step

    def __call__(self, x: np.ndarray, t: float, u: np.ndarray, tau: np.ndarray) -> np.ndarray:
        out = np.empty_like(x)
        self._call(self.S, self.EPT, self.RQ, self.RE2Q, self.A, x, u, out, t, self.h, self.orb, tau)
        return out


class BatchStep:
    """The compiled step of B cases at once, each case with its own stage matrices, orbit
    constants and held torque (``_etdrk4.step_batch``): each case's arithmetic is the one
    :class:`CompiledStep` does for it alone. Cases whose plants share one model (``shared``:
    the same stage matrices, e.g. a campaign's dispersions of the flight software) pass one
    set of matrices, which stays in the processor's cache."""

    MATRICES = ("S", "EPT", "RQ", "RE2Q", "A")

    def __init__(self, steps: list[CompiledStep], shared: bool = False):
        s0 = steps[0]
        self.h = s0.h
        self.B, self.m = len(steps), s0.S.shape[0]     # S: the (m, 18) transpose
        self.N = s0.A.shape[1]
        self.shared = bool(shared)
        stack = lambda name: np.ascontiguousarray(np.stack([getattr(s, name) for s in steps]), dtype=float)  # noqa: E731
        for n in self.MATRICES:
            setattr(self, n, getattr(s0, n) if self.shared else stack(n))
        self.orb = stack("orb")

    def __call__(self, X: np.ndarray, t: np.ndarray, U: np.ndarray, TAU: np.ndarray) -> np.ndarray:
        out = np.empty_like(X)
        _etdrk4.step_batch(self.B, self.m, self.N, self.shared, self.S, self.EPT, self.RQ, self.RE2Q, self.A,
                           np.ascontiguousarray(X), np.ascontiguousarray(U, dtype=float), out,
                           np.ascontiguousarray(t, dtype=float), self.h, self.orb,
                           np.ascontiguousarray(TAU, dtype=float))
        return out


SAMPLE = 16                  # the orbit sample in a plant output row (plant_step.h)


def wheel_constants(model) -> np.ndarray:
    """The ``wc`` row of ``_etdrk4.plant_step`` for a plant: its wheel axes (3 x N) and their
    pseudo-inverse (N x 3), row-major, the spin inertia, the torque and momentum limits, and its
    failed wheel (index or -1, its kind's code (wheel_failure.KIND_CODES), from [s], the
    friction's growth [N m / s])."""
    from ..wheel_failure import KIND_CODES
    w, f = model.wheels, model.wheel_failure
    fail = ((-1.0, 0.0, 0.0, 0.0) if f is None else
            (float(f.wheel), KIND_CODES[f.kind], float(f.from_s), float(f.growth_nm_per_s)))
    return np.concatenate([np.ravel(w.axes_body), np.ravel(model.A_pinv),
                           [w.spin_inertia_kgm2, w.max_torque_nm, w.max_momentum_nms, *fail]]).astype(float)


class CompiledPlant:
    """The plant step of B flexible plants with its outputs in one compiled call
    (``_etdrk4.plant_step``, the arithmetic of :mod:`..batch` in its order): ``step`` returns
    the new states, times, applied torques, saturation flags (B, 2, N) and output rows
    (B, 29 + 2 N + tip rows; :func:`..batch.compiled_outputs` reads them)."""

    def __init__(self, models, dt: float, shared: bool):
        m0 = models[0]
        self.dt, self.substeps = float(dt), m0.substeps
        h = self.dt / self.substeps
        self.batch = BatchStep([m.compiled_step(h) for m in models], shared)
        self.B, self.m, self.N = self.batch.B, self.batch.m, self.batch.N
        self.n = (self.m - 3) // 2
        self.shared = self.batch.shared
        self.wc = np.ascontiguousarray(np.stack([wheel_constants(m) for m in models]))
        T = [np.ascontiguousarray(m.sc.vehicle.tip_matrix, dtype=float) for m in (models[:1] if shared else models)]
        self.T = np.ascontiguousarray(np.stack(T))
        self.nt = self.T.shape[1]
        self.nx = 7 + self.N + 2 * self.n
        self.ny = 13 + SAMPLE + 2 * self.N + self.nt
        self.zero3 = np.zeros((self.B, 3))

    def _block(self):
        B, nx, N = self.B, self.nx, self.N
        a = np.empty(B * (nx + 1 + N + self.ny))
        i1, i2, i3 = B * nx, B * (nx + 1), B * (nx + 1 + N)
        return a[:i1].reshape(B, nx), a[i1:i2], a[i2:i3].reshape(B, N), a[i3:].reshape(B, self.ny)

    def step(self, X, t, U, DW=None, DE=None):
        Xn, tn, applied, Y = self._block()
        F = np.empty((self.B, 2, self.N), dtype=bool)
        bs = self.batch
        _etdrk4.plant_step(self.B, self.m, self.N, self.nt, self.substeps, self.shared, self.dt, DW is not None,
                           DE is not None, bs.S, bs.EPT, bs.RQ, bs.RE2Q, bs.A, bs.orb, self.wc, self.T,
                           X, t, np.ascontiguousarray(U, dtype=float),
                           self.zero3 if DW is None else np.ascontiguousarray(DW, dtype=float),
                           self.zero3 if DE is None else np.ascontiguousarray(DE, dtype=float),
                           Xn, tn, applied, F, Y)
        return Xn, tn, applied, F, Y

    def outputs(self, X, t) -> np.ndarray:
        """The output rows (B, ny) of the plants in the states ``X`` at the times ``t``."""
        Y = np.empty((self.B, self.ny))
        _etdrk4.plant_outputs(self.B, self.n, self.N, self.nt, self.shared, self.batch.orb, self.wc, self.T,
                              np.ascontiguousarray(X, dtype=float), np.ascontiguousarray(t, dtype=float), Y)
        return Y
