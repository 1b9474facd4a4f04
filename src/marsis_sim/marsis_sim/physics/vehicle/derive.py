"""Bus values derived from test results (the ``[T]`` entries of ``vehicle.yaml``).

:func:`bus_inertia_for_mode` solves for the bus inertia about one body axis that puts the
lowest flexible mode coupled to that axis at a measured frequency (the 0.0835 Hz open-loop
bus oscillation for pitch); :func:`bus_inertia_for_rigid_inertia` for the bus inertia that
gives the vehicle a required rigid inertia (the Table 3 / Table 4 relation ``J = Kp / wn^2``).
"""
from __future__ import annotations

import numpy as np
from scipy.optimize import brentq

from .model import Vehicle, with_bus
from .modes import AXES, first_coupled_mode_hz


def _with_axis(v: Vehicle, axis: int, value: float) -> Vehicle:
    J = v.params.bus_inertia_kgm2.copy()
    J[axis, axis] = value
    return with_bus(v, bus_inertia_kgm2=J)


def bus_inertia_for_mode(v: Vehicle, axis: str, target_hz: float,
                         bracket=(50.0, 1e5)) -> float:
    """Bus inertia [kg m^2] about ``axis`` (roll, yaw, pitch) for which the first flexible
    mode coupled to it is at ``target_hz``. The coupled mode falls towards the fixed-interface
    value as the bus inertia grows, so the root is unique in ``bracket``."""
    i = AXES.index(axis)
    g = lambda J: first_coupled_mode_hz(_with_axis(v, i, J), axis) - target_hz  # noqa: E731
    lo, hi = bracket
    if g(lo) * g(hi) > 0:
        raise ValueError(f"no bus {axis} inertia in {bracket} kg m^2 puts the first {axis}-coupled "
                         f"mode at {target_hz} Hz (it spans {g(lo) + target_hz:.5g}..{g(hi) + target_hz:.5g} Hz)")
    return float(brentq(g, lo, hi, xtol=1e-6, rtol=1e-12))


def bus_inertia_for_rigid_inertia(v: Vehicle, axis: str, vehicle_inertia_kgm2: float) -> float:
    """Bus inertia about ``axis`` that makes the vehicle's rigid inertia about it equal
    ``vehicle_inertia_kgm2``; negative when the booms alone carry more than that."""
    i = AXES.index(axis)
    booms = v.inertia_kgm2[i, i] - v.params.bus_inertia_kgm2[i, i]
    return float(vehicle_inertia_kgm2 - booms)


def closed_loop_inertia(kp: float, pole_hz: float) -> float:
    """``J = Kp / wn^2``: the inertia that a PD loop of stiffness ``kp`` turns into a rigid
    pole at ``pole_hz`` (natural frequency)."""
    return float(kp / (2 * np.pi * pole_hz) ** 2)


def fit_bus_to_spectrum(v: Vehicle, target_hz, x0=None, bounds=((0.1, 1e5), (0.01, 1e6))):
    """Bus mass and principal inertias (free of the public figures: for the ``paper_replica``
    set) that bring the vehicle's lowest flexible free-free frequencies closest to
    ``target_hz`` (relative least squares, log-space search). The inertias are searched as
    ``diag(b + c, a + c, a + b)`` from second moments ``a, b, c > 0`` of the bus's mass, so
    that every candidate is a possible rigid body (triangle inequality).
    Returns ``(mass_kg, diag inertia, fitted Hz)``; ``x0``: mass and diagonal inertia."""
    from scipy.optimize import least_squares

    from .modes import free_free_eigen
    target = np.asarray(target_hz, dtype=float)
    n_zero = 6 + v.params.wheels.count

    def inertia(x):
        a, b, c = np.exp(x[1:])
        return np.array([b + c, a + c, a + b])

    def build(x):
        return with_bus(v, bus_mass_kg=float(np.exp(x[0])), bus_inertia_kgm2=np.diag(inertia(x)))

    def resid(x):
        f, _ = free_free_eigen(build(x), n_zero + target.size)
        return f[n_zero:] / target - 1.0

    if x0 is None:
        x0 = [v.params.bus_mass_kg, *np.diag(v.params.bus_inertia_kgm2)]
    jx, jy, jz = x0[1:]
    moments = np.maximum(0.5 * np.array([jy + jz - jx, jx + jz - jy, jx + jy - jz]), 1e-3 * max(x0[1:]))
    (mlo, mhi), (jlo, jhi) = bounds
    lo = np.log([mlo, jlo, jlo, jlo])
    hi = np.log([mhi, jhi, jhi, jhi])
    start = np.log(np.concatenate([[x0[0]], moments]))
    sol = least_squares(resid, np.clip(start, lo + 1e-9, hi - 1e-9), bounds=(lo, hi),
                        diff_step=1e-4, xtol=1e-12, ftol=1e-12, max_nfev=500)
    return float(np.exp(sol.x[0])), inertia(sol.x), target * (1.0 + resid(sol.x))
