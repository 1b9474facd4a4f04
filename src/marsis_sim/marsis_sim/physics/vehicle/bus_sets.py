"""The bus of each parameter set, from the mass budget (no ROS imports).

* ``predictive`` (vehicle.yaml, the default): the bus of ``mass_budget.yaml`` alone, no
  frequency used to build it.
* ``calibrated`` (vehicle_calibrated.yaml): the same bus with its pitch inertia moved so that
  the mode it governs, the antisymmetric in-plane (XY) dipole mode, sits at the paper's
  open-loop bus oscillation, 0.0835 Hz (its text: "measured with the attitude loops open",
  the mode its 6 s + 6 s doublet was designed to excite; ``paper_reference.yaml``,
  ``published_results.open_loop.bus_oscillation_hz``). The paper's scenarios run this set, so
  that they show the paper's dynamics. Table 4's experimental 0.081 Hz (mode 11) is then 3 %
  off, and the audit says so; its other measured value, 0.078 Hz, is the symmetric mode,
  which the bus's inertia does not move (it couples to the bus's translation only, and a
  655 kg bus barely moves): the booms set it, calibrated to their own test (0.0746 Hz).
* ``paper_replica`` (vehicle_paper_replica.yaml): fitted freely to the paper's Table 2, not
  physical; not built here.

``marsis budget`` prints the budget and both buses, and with ``--write`` writes their blocks
into the two files (between ``# >>> bus`` and ``# <<< bus``), so that a bus inertia is never
typed: a test computes them again and compares.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from ...params import config_dir
from .mass_budget import Budget, is_rigid_body_inertia, load_budget

#: the paper's number the calibrated set is fitted to (paper_reference.yaml)
TARGET_KEY = ("published_results", "open_loop", "bus_oscillation_hz")


def target_hz() -> float:
    """The calibrated set's target [Hz]: the paper's open-loop bus oscillation."""
    from ..structure.report import reference
    d = reference()
    for k in TARGET_KEY:
        d = d[k]
    return float(d)


def target_text() -> str:
    return f"the paper's open-loop bus oscillation {target_hz():.4f} Hz (measured with the attitude loops open)"
FILES = {"predictive": "vehicle.yaml", "calibrated": "vehicle_calibrated.yaml"}
#: the flight software's model of each set's vehicle (what its feed-forward assumes)
FSW_FILES = {"predictive": "adcs_inertia_predictive.yaml", "calibrated": "adcs_inertia_calibrated.yaml"}
BEGIN, END = "# >>> bus", "# <<< bus"


@dataclass
class Bus:
    mass_kg: float
    com_m: np.ndarray
    inertia_kgm2: np.ndarray
    notes: list


def predictive(budget: Budget) -> Bus:
    return Bus(budget.mass_kg, budget.com_m, budget.inertia_kgm2(),
               [f"the mass budget ({len(budget.items)} items, mass_budget.yaml): no frequency used"])


def max_pitch_inertia(budget: Budget, half_sizes_xy=(0.75, 0.7)) -> float:
    """The largest bus pitch inertia the budget's masses allow: every item that sits inside
    the box moved to its corners in the X-Y section (the largest distance from the pitch
    axis), the wings and the antenna kept where they are (their own inertia included) [kg m^2]."""
    a, b = half_sizes_xy
    total = 0.0
    for it in budget.items:
        inside = abs(it.center_m[0]) <= a and abs(it.center_m[1]) <= b and abs(it.center_m[2]) <= 0.9
        if inside:
            total += it.mass_kg * (a * a + b * b)
        else:
            total += float(it.inertia_about(np.zeros(3))[2, 2])
    return total


def spread_inertia(J: np.ndarray, k: float) -> np.ndarray:
    """``J`` with the bus's mass spread in its X-Y plane by ``k``: the second moments
    ``a = sum m x^2`` and ``b = sum m y^2`` times ``k``, ``c = sum m z^2`` kept, so that every
    ``k > 0`` gives a rigid body (``J = diag(b + c, a + c, a + b)``)."""
    d = np.diag(J)
    a, b, c = 0.5 * (d.sum() - 2 * d)
    out = J.copy()
    out[0, 0], out[1, 1], out[2, 2] = k * b + c, k * a + c, k * (a + b)
    return out


def calibrated(budget: Budget, template) -> tuple[Bus, dict]:
    """The budget's bus with its mass spread in the X-Y plane (:func:`spread_inertia`) so that
    the mode its pitch inertia governs sits at :func:`target_hz`, and what that took
    (``template``: a vehicle whose booms and wheels to use)."""
    from scipy.optimize import brentq
    from .model import with_bus
    from .modes import first_coupled_mode_hz
    p = predictive(budget)
    f_target = target_hz()
    v = with_bus(template, bus_mass_kg=p.mass_kg, bus_com_bus_m=p.com_m, bus_inertia_kgm2=p.inertia_kgm2)

    def g(k):
        return first_coupled_mode_hz(with_bus(v, bus_inertia_kgm2=spread_inertia(p.inertia_kgm2, k)), "pitch") \
            - f_target
    k = float(brentq(g, 0.05, 1e3, xtol=1e-10, rtol=1e-12))
    J = spread_inertia(p.inertia_kgm2, k)
    bound = max_pitch_inertia(budget)
    info = {"measurement": target_text(), "target_hz": f_target, "parameter": "the spread k of the bus's mass in its X-Y plane (the second "
            "moments sum m x^2 and sum m y^2 times k): the pitch inertia, with roll and yaw as a rigid body needs",
            "k": k, "budget_kgm2": float(p.inertia_kgm2[2, 2]), "calibrated_kgm2": float(J[2, 2]),
            "calibrated_diag_kgm2": np.diag(J).tolist(), "factor": float(J[2, 2] / p.inertia_kgm2[2, 2]),
            "max_realisable_kgm2": bound, "realisable": bool(J[2, 2] <= bound and is_rigid_body_inertia(J))}
    notes = [f"the mass budget, its mass spread in the X-Y plane x{k:.3f} to fit {target_text()} (the antisymmetric XY "
             f"dipole mode): pitch {info['budget_kgm2']:.1f} -> {J[2, 2]:.1f} kg m^2",
             f"NOT REALISABLE: the budget's masses allow at most {bound:.1f} kg m^2 about pitch (everything in the "
             f"box at its corners), {J[2, 2] / bound:.2f} times less" if not info["realisable"] else
             f"realisable: the budget's masses allow up to {bound:.1f} kg m^2 about pitch"]
    return Bus(p.mass_kg, p.com_m, J, notes), info


@lru_cache(maxsize=4)
def _budget_pitch(path: str | None) -> tuple[float, float]:
    b = load_budget(path)
    return float(b.inertia_kgm2()[2, 2]), max_pitch_inertia(b)


def realism(plant_params: dict) -> dict:
    """Which vehicle a run's plant builds and what it costs in realism: the bus's pitch
    inertia against the mass budget's and the most its masses allow [kg m^2]."""
    if (plant_params.get("plant") or {}).get("model", "flexible") == "rigid":
        J = plant_params["spacecraft"]["inertia_kgm2"]
        return {"set": "rigid", "pitch_inertia_kgm2": float(J[8])}
    v = plant_params["vehicle"]
    J = float(v["bus"]["inertia_kgm2"][8])
    budget, most = _budget_pitch(None)
    return {"set": str(v.get("set", "?")), "bus_pitch_inertia_kgm2": J, "budget_pitch_inertia_kgm2": budget,
            "max_realisable_pitch_kgm2": most, "realisable": J <= most * (1 + 1e-9)}


def block(bus: Bus, set_name: str) -> str:
    """The YAML of a bus (indented for vehicle.yaml's ``vehicle:`` mapping), with its notes."""
    J = bus.inertia_kgm2
    rows = ",\n".join("                       " + ", ".join(f"{x:.6f}" for x in J[i]) for i in range(3))
    lines = [BEGIN + f": written by `marsis budget --write` ({set_name}); do not edit, edit mass_budget.yaml",
             *[f"      # {n}" for n in bus.notes],
             "      bus:",
             f"        mass_kg: {bus.mass_kg:.6f}",
             f"        com_m: [{', '.join(f'{x:.6f}' for x in bus.com_m)}]",
             "        # about the bus centre of mass [kg m^2]; the wheels' mass is in the platform item, their",
             "        # rotors locked (mass_budget.yaml)",
             "        inertia_kgm2: [" + rows.lstrip() + "]",
             "      " + END]
    return "\n".join(lines)


def buses(budget: Budget | None = None):
    """Both sets' buses and the calibration's record (the predictive set's booms and wheels)."""
    from ...params import plant_parameters
    from .model import Vehicle, VehicleParams
    budget = budget or load_budget()
    p = predictive(budget)
    bus = {"mass_kg": p.mass_kg, "com_m": p.com_m.tolist(), "inertia_kgm2": p.inertia_kgm2.ravel().tolist()}
    template = Vehicle(VehicleParams.from_dict(plant_parameters("predictive", vehicle={"bus": bus})))
    cal, info = calibrated(budget, template)
    return {"predictive": predictive(budget), "calibrated": cal}, info


def fsw_inertia_text(set_name: str, inertia_kgm2: np.ndarray, mass_kg: float) -> str:
    """The flight software's parameter file of a set: the undeformed vehicle's inertia about
    its centre of mass (bus and booms, wheels locked), which its feed-forward assumes."""
    J = np.asarray(inertia_kgm2)
    rows = ",\n".join("                     " + ", ".join(f"{x:.6f}" for x in J[i]) for i in range(3))
    return "\n".join([
        f"# The flight software's model of the `{set_name}` vehicle: written by `marsis budget --write`",
        "# from the same bus and booms the plant builds (vehicle*.yaml, booms_calibrated.yaml); do not edit.",
        "# Inertia of the undeformed vehicle (bus + booms, wheels locked) about its centre of mass [kg m^2]:",
        "# what the feed-forward of the nadir hold assumes. A scenario gives it to the adcs node after",
        "# spacecraft.yaml; the launcher refuses a flexible run whose plant set is not `model_set`.",
        "/**:", "  ros__parameters:", "    spacecraft:", f"      model_set: {set_name}",
        "      inertia_kgm2: [" + rows.lstrip() + "]", f"      mass_kg: {mass_kg:.6f}", ""])


def write_fsw_files(config: Path) -> list[Path]:
    from ...params import plant_parameters
    from .model import Vehicle, VehicleParams
    out = []
    for name, f in FSW_FILES.items():
        v = Vehicle(VehicleParams.from_dict(plant_parameters(name, config)))
        path = config / f
        path.write_text(fsw_inertia_text(name, v.inertia_kgm2, float(v.rigid_mass[0, 0])))
        out.append(path)
    return out


def write_blocks(config: Path | None = None) -> list[Path]:
    config = config or config_dir()
    bs, _ = buses(load_budget(config / "mass_budget.yaml"))
    out = []
    for name, f in FILES.items():
        path = config / f
        text = path.read_text()
        new = re.sub(rf"      {re.escape(BEGIN)}.*?{re.escape(END)}", lambda _m: "      " + block(bs[name], name),
                     text, count=1, flags=re.S)
        if new == text and BEGIN not in text:
            raise ValueError(f"{path}: no '{BEGIN}' ... '{END}' block to write the bus into")
        path.write_text(new)
        out.append(path)
    return out + write_fsw_files(config)


def markdown(budget: Budget) -> str:
    """The budget's items and both buses as Markdown (the documentation's page)."""
    c = budget.com_m
    L = [f"Mass {budget.mass_kg:.2f} kg, centre of mass [{', '.join(f'{x:.4f}' for x in c)}] m (body axes, from the "
         f"box's centre). Inertias about the budget's centre of mass [kg m^2]:", "",
         "| item | mass [kg] | Jxx | Jyy | Jzz |", "|---|---|---|---|---|"]
    for it in budget.items:
        J = it.inertia_about(c)
        L.append(f"| {it.name} | {it.mass_kg:.2f} | {J[0, 0]:.2f} | {J[1, 1]:.2f} | {J[2, 2]:.2f} |")
    J = budget.inertia_kgm2()
    L.append(f"| **total** | {budget.mass_kg:.2f} | {J[0, 0]:.2f} | {J[1, 1]:.2f} | {J[2, 2]:.2f} |")
    bs, info = buses(budget)
    L += ["", "| set | bus inertia diagonal [kg m^2] | how |", "|---|---|---|"]
    for name, b in bs.items():
        L.append(f"| {name} | {', '.join(f'{x:.2f}' for x in np.diag(b.inertia_kgm2))} | {'; '.join(b.notes)} |")
    return "\n".join(L) + "\n"


def cmd_budget(a) -> int:
    budget = load_budget()
    if getattr(a, "markdown", None):
        Path(a.markdown).write_text(markdown(budget))
        print(f"wrote {a.markdown}")
    print(f"mass budget (mass_budget.yaml): {budget.mass_kg:.2f} kg, centre of mass "
          f"[{', '.join(f'{x:.4f}' for x in budget.com_m)}] m")
    print(f"  {'item':<20} {'mass kg':>8} {'Jxx':>9} {'Jyy':>9} {'Jzz':>9}   (about the bus centre of mass)")
    c = budget.com_m
    for it in budget.items:
        J = it.inertia_about(c)
        print(f"  {it.name:<20} {it.mass_kg:8.2f} {J[0, 0]:9.2f} {J[1, 1]:9.2f} {J[2, 2]:9.2f}")
    J = budget.inertia_kgm2()
    print(f"  {'total':<20} {budget.mass_kg:8.2f} {J[0, 0]:9.2f} {J[1, 1]:9.2f} {J[2, 2]:9.2f}")
    bs, info = buses(budget)
    print(f"predictive bus: inertia diag {np.diag(bs['predictive'].inertia_kgm2).round(2).tolist()} kg m^2")
    print(f"calibrated bus: inertia diag {np.round(info['calibrated_diag_kgm2'], 2).tolist()} kg m^2 (the mass spread "
          f"x{info['k']:.3f} in X-Y; pitch x{info['factor']:.2f}) for {info['measurement']}; "
          f"{'realisable' if info['realisable'] else 'NOT realisable'} (the budget allows at most "
          f"{info['max_realisable_kgm2']:.1f} kg m^2)")
    if a.write:
        for p in write_blocks():
            print(f"wrote {p}")
    return 0
