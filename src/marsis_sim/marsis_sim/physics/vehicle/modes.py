"""Free-free modal analysis of the integrated vehicle: the six rigid-body and the wheel-spin
zeros, then the flexible modes, each labelled by what moves.

Labels (:class:`VehicleMode`):

* ``booms``: the booms holding at least 10 % of the mode's modal kinetic energy;
* ``symmetry`` of the two dipoles, from their tip deflections in body axes: ``symmetric``
  (tips move the same way: couples to bus translation), ``antisymmetric`` (opposite: couples
  to bus rotation), or ``-`` when one dipole dominates or the booms do not both move;
* ``plane``: the body plane spanned by the dominant boom's axis and its tip's transverse
  motion (``XY``, ``YZ``, ``XZ``), or ``axial/torsion`` when the tip hardly moves sideways;
* ``bus_axis``: the body axis of the bus rotation in the mode (``roll``, ``yaw``, ``pitch``),
  ``translation`` when the bus translates more than it turns (per unit of the vehicle's
  rigid mass or inertia), or ``-`` for a mode that leaves the bus still.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..structure.boom import low_modes
from .model import Vehicle

AXES = ("roll", "yaw", "pitch")          # body X, Y, Z
ZERO_HZ = 1e-6                          # below this a free-free frequency counts as zero


@dataclass(frozen=True)
class VehicleMode:
    frequency_hz: float
    kind: str                # rigid, wheel, flexible
    booms: tuple[str, ...]
    symmetry: str
    plane: str
    bus_axis: str

    def label(self) -> str:
        if self.kind != "flexible":
            return self.kind
        return (f"{'+'.join(self.booms) or '-'} {self.symmetry} {self.plane}, bus {self.bus_axis}")


def free_free_eigen(v: Vehicle, n: int | None = None):
    """Undamped free-free eigenpairs: frequencies [Hz] ascending and M-normalised vectors
    (the ``n`` lowest; all when None), solved for high relative accuracy (:func:`low_modes`)."""
    M, _, K = v.free_free_matrices(0.0)
    lam, X = low_modes(K, M, M.shape[0] if n is None else n)
    return np.sqrt(np.clip(lam, 0.0, None)) / (2 * np.pi), X


def _plane(boom_axis_body: np.ndarray, tip: np.ndarray) -> str:
    """Body plane spanned by a boom's axis and its tip's transverse motion."""
    a = int(np.argmax(np.abs(boom_axis_body)))
    d = np.abs(tip)
    d[a] = 0.0
    return "".join(sorted("XYZ"[a] + "XYZ"[int(np.argmax(d))]))


def classify_mode(v: Vehicle, f_hz: float, x: np.ndarray) -> VehicleMode:
    N = v.params.wheels.count
    eta = x[6 + N:]
    energy = {b.mount.name: float(eta[b.index] @ eta[b.index]) for b in v.blocks}
    total = sum(energy.values())
    moving = tuple(n for n, e in energy.items() if e > 0.1 * total)
    tips = dict(zip(v.boom_names, v.tip_deflection_body_m(eta)))
    dip = [b.mount.name for b in v.blocks if b.mount.model == "dipole"]
    symmetry = "-"
    if len(dip) == 2 and all(d in moving for d in dip):
        s = tips[dip[0]] @ tips[dip[1]] / max(np.linalg.norm(tips[dip[0]]) * np.linalg.norm(tips[dip[1]]), 1e-300)
        symmetry = "symmetric" if s > 0.5 else "antisymmetric" if s < -0.5 else "-"
    lead = max(energy, key=energy.get)
    tip = tips[lead]
    axis_b = next(b.mount.C_boom_to_body[:, 0] for b in v.blocks if b.mount.name == lead)
    transverse = tip - (tip @ axis_b) * axis_b
    plane = (_plane(axis_b, transverse) if np.linalg.norm(transverse) > 1e-3 * np.sqrt(energy[lead])
             else "axial/torsion")
    # bus motion per unit rigid mass / inertia (so translation and rotation compare)
    J = np.diag(v.inertia_kgm2)
    rot = np.abs(x[3:6]) * np.sqrt(J)
    tra = np.linalg.norm(x[0:3]) * np.sqrt(v.mass_kg)
    if max(rot.max(), tra) < 1e-6:
        axis = "-"
    elif tra > rot.max():
        axis = "translation"
    else:
        axis = AXES[int(np.argmax(rot))]
    return VehicleMode(float(f_hz), "flexible", moving, symmetry, plane, axis)


def vehicle_modes(v: Vehicle, n_flexible: int | None = None) -> list[VehicleMode]:
    """Every zero mode and the ``n_flexible`` lowest flexible modes (all when None)."""
    n_zero = 6 + v.params.wheels.count
    f, X = free_free_eigen(v, None if n_flexible is None else n_zero + n_flexible)
    zero = f < ZERO_HZ
    if zero.sum() != n_zero or zero[n_zero:].any():
        raise ValueError(f"expected {n_zero} zero modes (6 rigid, {n_zero - 6} wheel), found {zero.sum()}")
    # the zero modes span one subspace; its bus-motion part has rank 6 (rigid), the rest spins wheels
    rank = int(np.sum(np.linalg.svd(X[:6, :n_zero], compute_uv=False) > 1e-9))
    out = [VehicleMode(0.0, "rigid" if i < rank else "wheel", (), "-", "-", "-") for i in range(n_zero)]
    last = f.size if n_flexible is None else min(f.size, n_zero + n_flexible)
    out += [classify_mode(v, f[i], X[:, i]) for i in range(n_zero, last)]
    return out


def first_coupled_mode_hz(v: Vehicle, axis: str) -> float:
    """Frequency [Hz] of the lowest flexible mode whose bus motion is about ``axis``."""
    for m in vehicle_modes(v, 40):
        if m.kind == "flexible" and m.bus_axis == axis:
            return m.frequency_hz
    raise ValueError(f"no flexible mode couples to {axis} among the 40 lowest")
