"""Calibration of a boom model to measured frequencies (the paper tuned its hinge springs
by hand to the first tested mode; here a bounded least-squares fit does it).

Free parameters, each with bounds that keep it physical (searched in log space):

* ``EI_nm2``               bending stiffness of the tube between splices;
* ``hinge_k_about_y``      splice spring about y; the z spring follows the tested 2.6 ratio
                           unless ``hinge_k_about_z`` is free too (then the fitted ratio is
                           reported beside the tested one);
* ``mass_per_length``      of the tube and conductor, within what public mass data allow;
* ``hinge_mass``           lumped mass of the fold-hinge hardware at each splice;
* ``root_scale``           (only where the root springs were not measured: the monopole)
                           a common factor on both root springs, keeping their tested ratio.

The residual is the relative frequency error of the lowest 20 modes against the table, the
first pair weighted ``first_pair_weight`` times (the tested fundamental the paper matched).
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from scipy.optimize import least_squares

from .beam import Section
from .boom import BoomParams, Springs, boom_frequencies_hz
from .modal import boom_modes

BOUNDS = {  # physical ranges (see ros_ws/config/booms.yaml for the reasoning)
    "EI_nm2": (20.0, 500.0),          # 25 mm tube: E <= 45 GPa, wall <= 1.8 mm
    "hinge_k_about_y": (10.0, 1.0e6),
    "hinge_k_about_z": (10.0, 1.0e6),
    "mass_per_length": (0.04, 0.30),  # 0.3 mm glass wall (0.045 kg/m) .. 47 m in 12-17 kg
    "hinge_mass": (1e-3, 0.3),        # fold hinge + latch hardware per splice
    "root_scale": (0.25, 4.0),        # monopole root latch vs the tested 20 m one
}


#: a 0.3 mm glass-fibre wall of the 25 mm tube alone, per metre [kg/m] (booms.yaml: [M][A])
BARE_WALL_KG_M = 0.045


def fit_bounds_reached(booms: dict, rtol: float = 1e-4) -> list[dict]:
    """The calibrated booms' fitted parameters that sit on a bound of :data:`BOUNDS` (the
    ``booms`` section of booms_calibrated.yaml): a fit that pushes against a physical limit
    says the model wants what no such tube has. Each: boom, parameter, value, bound, which
    (``floor`` or ``ceiling``)."""
    tested_root = booms["dipole"]["root"]["k_about_y_nm_per_rad"]
    out = []
    for name, b in booms.items():
        h = b.get("hinge", {})
        values = {"EI_nm2": b.get("EI_nm2"), "mass_per_length": b.get("mass_per_length_kg_m"),
                  "hinge_k_about_y": h.get("k_about_y_nm_per_rad"), "hinge_mass": h.get("mass_kg"),
                  "root_scale": None if name == "dipole" else b["root"]["k_about_y_nm_per_rad"] / tested_root}
        for k, v in values.items():
            if v is None:
                continue
            lo, hi = BOUNDS[k]
            for bound, which in ((lo, "floor"), (hi, "ceiling")):
                if abs(v / bound - 1) <= rtol:
                    out.append({"boom": name, "parameter": k, "value": float(v), "bound": bound, "which": which})
    return out


@dataclass
class CalibrationResult:
    params: BoomParams
    values: dict               # fitted value of each free parameter
    model_hz: np.ndarray
    target_hz: np.ndarray
    kinds: list

    @property
    def relative_error(self) -> np.ndarray:
        return self.model_hz / self.target_hz - 1.0

    @property
    def rms_relative_error(self) -> float:
        return float(np.sqrt(np.mean(self.relative_error**2)))


def apply(p: BoomParams, v: dict) -> BoomParams:
    """``p`` with the free-parameter values ``v`` substituted."""
    s = p.section
    r2 = s.rho_Ip_kgm / s.mass_per_length_kg_m          # tube radius squared
    g_over_e = s.GJ_nm2 / (2 * s.EI_y_nm2)
    m = v.get("mass_per_length", s.mass_per_length_kg_m)
    EI = v.get("EI_nm2", s.EI_y_nm2)
    sec = Section.tube_from_stiffness(EI, np.sqrt(r2), g_over_e, m, s.rho_I_kgm > 0,
                                      s.EI_z_nm2 / s.EI_y_nm2, s.lumped)
    ratio = p.hinge.about_z / p.hinge.about_y
    ky = v.get("hinge_k_about_y", p.hinge.about_y)
    kz = v.get("hinge_k_about_z", ratio * ky)
    out = replace(p, section=sec, hinge=Springs(p.hinge.about_x, ky, kz))
    if "hinge_mass" in v:
        out = replace(out, hinge_mass_kg=v["hinge_mass"])
    if "root_scale" in v:
        sc = v["root_scale"]
        out = replace(out, root=Springs(p.root.about_x, sc * p.root.about_y, sc * p.root.about_z))
    return out


def calibrate(p: BoomParams, target_hz, free=("EI_nm2", "hinge_k_about_y", "mass_per_length"),
              first_pair_weight: float = 20.0) -> CalibrationResult:
    """Least-squares fit of ``free`` parameters of ``p`` to ``target_hz`` (ascending)."""
    target = np.asarray(target_hz, dtype=float)
    n = target.size
    w = np.ones(n)
    w[:2] = first_pair_weight
    lo = np.log([BOUNDS[k][0] for k in free])
    hi = np.log([BOUNDS[k][1] for k in free])
    start = {"EI_nm2": p.section.EI_y_nm2, "hinge_k_about_y": p.hinge.about_y,
             "hinge_k_about_z": p.hinge.about_z,
             "mass_per_length": p.section.mass_per_length_kg_m, "root_scale": 1.0,
             "hinge_mass": max(p.hinge_mass_kg, 0.02)}
    x0 = np.clip(np.log([start[k] for k in free]), lo + 1e-9, hi - 1e-9)

    def resid(x):
        f = boom_frequencies_hz(apply(p, dict(zip(free, np.exp(x)))), n)
        return w * (f / target - 1.0)

    sol = least_squares(resid, x0, bounds=(lo, hi), x_scale=1.0, diff_step=1e-3, xtol=1e-10,
                        ftol=1e-12, max_nfev=400)
    if not sol.success:
        raise RuntimeError(f"calibration of {p.name} did not converge: {sol.message}")
    v = dict(zip(free, np.exp(sol.x).tolist()))
    fitted = apply(p, v)
    m = boom_modes(fitted, n)
    return CalibrationResult(fitted, v, m.frequencies_hz, target, m.kind)
