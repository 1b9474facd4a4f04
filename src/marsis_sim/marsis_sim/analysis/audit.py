"""``marsis audit``: every number of the paper's Tables 2-4 and of its time-domain text beside
the project's value under each parameter set, with the difference, and the computations that
show where no physically consistent parameters reproduce a number.

Values come from the vehicle's free-free modes (Table 2, Table 4 open loop), its closed loop
with Table 3's gains (Table 4 closed loop, python-control), the nonlinear plant in open loop
(in process) and the sampled linear closed loop driven by the doublet (python-control); the
recorded ROS runs are held against the latter by the test suite.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path

import control
import numpy as np
from scipy.optimize import brentq

from ..params import DEFAULT_SET, PARAMETER_SETS, config_dir, node_parameters, plant_parameters
from ..physics.disturbance import TorqueProfile
from ..physics.plant_model import PlantModel
from ..simulate import simulate
from ..physics.structure.report import reference
from ..physics.vehicle.model import Vehicle, load_vehicle, with_bus
from ..physics.vehicle.modes import free_free_eigen, vehicle_modes
from ..physics.vehicle.statespace import closed_loop, pd_gain, state_space
from .metrics import ARCSEC_RAD, fit_damped_sine, fit_damped_sines, settling_time, settling_time_p2p

SETS = tuple(PARAMETER_SETS)
DEFAULT = DEFAULT_SET
RPM = 60.0 / (2 * np.pi)


def gains() -> tuple[np.ndarray, np.ndarray]:
    """Table 3 as the flight software's parameter file holds it (body X, Y, Z)."""
    g = node_parameters(config_dir() / "adcs.yaml", "adcs")["gains"]
    axes = ("roll", "yaw", "pitch")
    return (np.array([g[a]["kp_nm_per_rad"] for a in axes]),
            np.array([g[a]["kd_nms_per_rad"] for a in axes]))


def doublet() -> TorqueProfile:
    return TorqueProfile.from_dict(node_parameters(config_dir() / "disturbance.yaml", "disturbance"))


@dataclass
class Run:
    """A doublet run's time histories (pitch and its wheel) and metrics."""

    t: np.ndarray
    euler_rad: np.ndarray          # n x 3 (roll, pitch, yaw)
    pitch_wheel_rad_s: np.ndarray
    pitch_wheel_nms: np.ndarray
    metrics: dict = field(default_factory=dict)


def linear_closed_loop_run(v: Vehicle, dt: float, duration_s: float, profile: TorqueProfile) -> Run:
    """The sampled closed loop (zero-order hold, command of step k from the state at t_k)
    driven by the doublet through the wheels, by python-control."""
    lin = state_space(v)
    kp, kd = gains()
    sys = closed_loop(lin, pd_gain(lin, kp, kd, v.wheel_axes), dt)
    n = int(round(duration_s / dt))
    T = np.arange(n + 1) * dt
    U = np.zeros((sys.ninputs, n + 1))
    P = np.linalg.pinv(v.wheel_axes)
    for k in range(n):
        U[:lin.n_wheels, k] = -P @ profile.torque_body_nm(k * dt + 0.5 * dt)
    y = control.forced_response(sys, T, U).outputs
    theta = y[0:3].T                     # small angles about X, Y, Z = roll, yaw, pitch
    w = y[6 + 2]                         # the pitch (Z) wheel
    return Run(T, np.column_stack([theta[:, 0], theta[:, 2], theta[:, 1]]), w,
               v.spin_inertia * w)


def nonlinear_open_loop_run(set_name: str, dt: float, duration_s: float, profile: TorqueProfile,
                            damping_ratio: float) -> Run:
    m = PlantModel(plant_parameters(set_name, vehicle={"damping_ratio": damping_ratio}))
    tr = simulate(m, dt, int(round(duration_s / dt)), None, profile)
    return Run(tr.t_s, tr.euler_rad, tr.wheel_speed_rad_s[:, 2], tr.wheel_momentum_nms[:, 2])


def closed_loop_metrics(r: Run, t_end_input: float) -> dict:
    pitch = r.euler_rad[:, 1]
    late = r.t >= t_end_input + 10.0
    return {"peak_pitch_deg": float(np.rad2deg(np.abs(pitch).max())),
            "peak_yaw_rad": float(np.abs(r.euler_rad[:, 2]).max()),
            "settling_subarcsec_s": settling_time(r.t, pitch, t_end_input, ARCSEC_RAD, center=0.0),
            "residual_amplitude_arcsec": float(np.abs(pitch[late]).max() / ARCSEC_RAD),
            "wheel_peak_rpm": float(np.abs(r.pitch_wheel_rad_s).max() * RPM),
            "wheel_momentum_change_nms": float(np.abs(r.pitch_wheel_nms - r.pitch_wheel_nms[0]).max())}


def open_loop_metrics(r: Run, t_end_input: float) -> dict:
    pitch = r.euler_rad[:, 1]
    after = r.t >= t_end_input + 3.0
    fit = fit_damped_sine(r.t[after], pitch[after])
    p2p = np.deg2rad(0.002)
    settle = settling_time_p2p(r.t, pitch, t_end_input, p2p, 1.0 / fit.frequency_hz)
    extrapolated = np.isnan(settle)
    if extrapolated:   # the fitted envelope, 2 a exp(-zeta wn (t - t_fit)), reaching p2p
        wn = 2 * np.pi * fit.frequency_hz / np.sqrt(1 - fit.damping**2)
        t_fit = r.t[after][0]
        settle = float(t_fit - t_end_input + np.log(2 * fit.amplitude / p2p) / (fit.damping * wn))
    return {"bus_oscillation_hz": fit.frequency_hz, "bus_damping": fit.damping,
            "final_pitch_deg": float(np.rad2deg(pitch[-1])),
            "peak_roll_yaw_deg": float(np.rad2deg(np.abs(r.euler_rad[:, [0, 2]]).max())),
            "settling_0p002deg_p2p_s": settle, "settling_extrapolated": bool(extrapolated)}


# ---- bounds: where no physical parameters reproduce a number ------------------------------
def bus_mass_for_symmetric_rise(v: Vehicle, rise: float) -> float:
    """Bus mass [kg] at which the symmetric in-plane dipole mode sits ``rise`` (e.g. 0.12)
    above the boom's fixed-interface value; the symmetric mode only feels the bus's mass."""
    f_boom = v.blocks[0].modes.frequencies_hz[0]

    def g(m):
        for md in vehicle_modes(with_bus(v, bus_mass_kg=m), 8):
            if md.kind == "flexible" and md.symmetry == "symmetric" and md.plane == "XY":
                return md.frequency_hz / f_boom - 1.0 - rise
        raise ValueError("no symmetric XY dipole mode")
    return float(brentq(g, 1e-2, 1e4, rtol=1e-8))


def real_pole_inertia(kp: float, kd: float, f_hz: float) -> float:
    """Inertia for which ``J s^2 + Kd s + Kp`` has a real root at ``s = -2 pi f``."""
    s = 2 * np.pi * f_hz
    return float((kd * s - kp) / s**2)


def rigid_peak_pitch_bound(dt: float, profile: TorqueProfile, duration_s: float = 60.0) -> dict:
    """The largest peak pitch [deg] any rigid vehicle inertia gives with Table 3's pitch gains
    and this doublet (the sampled loop ``J theta'' = -Kp theta - Kd theta' + tau``), and the
    inertia that gives it: no rigid inertia gives more."""
    from scipy.optimize import minimize_scalar
    kp, kd = gains()
    n = int(round(duration_s / dt))
    tau = np.array([profile.magnitude(k * dt + 0.5 * dt) for k in range(n)])

    def peak(logJ):
        J = np.exp(logJ)
        sysd = control.c2d(control.ss([[0, 1], [-kp[2] / J, -kd[2] / J]], [[0], [1 / J]], [[1, 0]], [[0]]), dt)
        y = control.forced_response(sysd, np.arange(n) * dt, tau).outputs
        return -float(np.rad2deg(np.abs(y).max()))
    grid = np.linspace(np.log(10.0), np.log(1e5), 60)
    g = min(grid, key=peak)
    r = minimize_scalar(peak, bracket=(g - 0.2, g, g + 0.2), tol=1e-8)
    return {"max_peak_pitch_deg": -float(r.fun), "at_inertia_kgm2": float(np.exp(r.x))}


def boom_inertia_split(v: Vehicle) -> dict:
    """The dipoles' inertia about yaw, and how much of it the fitted hinge masses carry."""
    from dataclasses import replace
    total = float(v.inertia_kgm2[1, 1] - v.params.bus_inertia_kgm2[1, 1])
    bare = {k: replace(b, hinge_mass_kg=0.0) for k, b in v.params.booms.items()}
    vb = Vehicle(replace(v.params, booms=bare))
    tubes = float(vb.inertia_kgm2[1, 1] - vb.params.bus_inertia_kgm2[1, 1])
    return {"booms_about_yaw_kgm2": total, "bare_tubes_kgm2": tubes, "fitted_hinge_masses_kgm2": total - tubes}


# ---- the whole audit -----------------------------------------------------------------------
@dataclass
class Row:
    item: str
    paper: float | None
    unit: str
    values: dict
    note: str = ""


def audit(dt: float = 0.1, duration_s: float = 100.0) -> dict:
    from . import audit_poles as ap
    ref = reference()
    t2 = ref["table2_frequencies_hz"]
    t4 = ref["table4"]
    prof = doublet()
    t_end = prof.start_s + 2 * prof.pulse_s
    kp, kd = gains()
    rows: list[Row] = []
    integrated, runs, vehicles, tab4, residual = {}, {}, {}, {}, {}
    for s in SETS:
        v = vehicles[s] = load_vehicle(s)
        f, _ = free_free_eigen(v, 29)
        integrated[s] = f.tolist()
        tab4[s] = ap.table4(v, kp, kd)
        runs[s] = {"open_2pct": open_loop_metrics(nonlinear_open_loop_run(s, dt, duration_s, prof, 0.02), t_end)}
        residual[s] = {}
        for z in (0.02, 0.05):
            vz = load_vehicle(s, z)
            r = linear_closed_loop_run(vz, dt, duration_s, prof)
            runs[s][f"closed_{int(round(100 * z))}pct"] = closed_loop_metrics(r, t_end)
            lr = ap.linear_residual(vz, kp, kd, dt, duration_s, prof, t_end + 10.0)
            fit = fit_damped_sines(lr["t_s"], lr["pitch_rad"], [(c["frequency_hz"], c["damping"])
                                                               for c in lr["components"][:2]])
            residual[s][f"{int(round(100 * z))}pct"] = {
                "components": lr["components"],
                "fit": [{"frequency_hz": c.natural_frequency_hz, "damping": c.damping,
                         "amplitude_arcsec": c.amplitude / ARCSEC_RAD, "half_amplitude_s": c.half_amplitude_s}
                        for c in fit]}
    # Table 2 boom columns (the booms' modes each vehicle was built from) and integrated column
    for col in ("dipole", "monopole"):
        vals = {}
        for s in SETS:
            fb = vehicles[s].boom_modes[col].frequencies_hz
            if fb.size < 20:
                raise ValueError(f"set {s}: vehicle.modes_per_boom must be >= 20 to compare Table 2")
            vals[s] = 100 * float(np.sqrt(np.mean((fb[:20] / np.array(t2[col]) - 1) ** 2)))
        rows.append(Row(f"Table 2 {col} column, RMS error over 20 modes", 0.0, "%", vals))
    ti = np.array(t2["integrated_spacecraft"])
    rows.append(Row("Table 2 integrated: zero modes (rigid + wheel)", 9, "",
                    {s: int(np.sum(np.array(integrated[s]) < 1e-6)) for s in SETS}))
    for i in range(9, 29):
        rows.append(Row(f"Table 2 integrated mode {i + 1}", float(ti[i]), "Hz",
                        {s: integrated[s][i] for s in SETS}, "the k-th lowest (a spectrum, compared as one)"))
    rows.append(Row("Table 2 integrated, RMS error over modes 10-29", 0.0, "%",
                    {s: 100 * float(np.sqrt(np.mean((np.array(integrated[s][9:]) / ti[9:] - 1) ** 2)))
                     for s in SETS}))
    # Table 4: each pole paired with the project's pole of the same mode
    for col, key, modes in (("open-loop pole", "open_loop", [m for m, f in zip(t4["mode"], t4["open_loop"]) if f]),
                            ("closed-loop pole", "closed_loop", list(t4["mode"])),
                            ("experimental", "experimental",
                             [m for m, f in zip(t4["mode"], t4["experimental"]) if f])):
        paper = {"open_loop": ap.PAPER_OPEN_LOOP, "closed_loop": ap.PAPER_CLOSED_LOOP,
                 "experimental": ap.PAPER_EXPERIMENTAL}[key]
        for m, (pv, ident) in zip(modes, paper):
            vals, notes = {}, []
            for s in SETS:
                t = tab4[s][key]
                hit = next((r for r in t["pairs"] if r["paper_hz"] == pv), None)
                vals[s] = None if hit is None else hit["ours_hz"]
                if s == DEFAULT and hit is not None:
                    notes.append(f"paired by mode: {hit['ours']}")
                elif s == DEFAULT:
                    notes.append("no counterpart in the project's vehicle" + (
                        " (its loops are underdamped on every axis: no real pole)" if ident["kind"] == "real" else ""))
            rows.append(Row(f"Table 4 {col}, mode {m} ({ap.ident_label(ident)})", pv, "Hz", vals,
                            "; ".join(notes) + ("; measured: outranks the model" if key == "experimental" else "")))
        rows.append(Row(f"Table 4 {col}s, RMS error over the pairs", 0.0, "%",
                        {s: tab4[s][key]["rms_pct"] for s in SETS}, "the poles paired by mode identity"))
    R = lambda key, case: {s: runs[s][case][key] for s in SETS}  # noqa: E731
    rows += [
        Row("open loop: bus oscillation (2 %)", 0.0835, "Hz", R("bus_oscillation_hz", "open_2pct"),
            "nonlinear plant, loops open, damped-sine fit; the paper's 0.0835 is its model's Table 2 pair (0.083576), "
            "its measured values are Table 4's 0.078 / 0.081"),
        Row("open loop: peak roll/yaw", 0.0, "deg", R("peak_roll_yaw_deg", "open_2pct"), "'essentially unaffected'"),
        Row("open loop: pitch after the doublet (a step)", None, "deg", R("final_pitch_deg", "open_2pct")),
        Row("open loop: settling to 0.002 deg p-p (2 %)", 77.0, "s", R("settling_0p002deg_p2p_s", "open_2pct"),
            "after the input ends; extrapolated from the fitted decay where the 100 s run ends first"),
    ]
    yaw = {s: ap.yaw_residual_statement(vehicles[s], kp, kd, runs[s]["closed_2pct"]["peak_yaw_rad"]) for s in SETS}
    for z in (2, 5):
        c = f"closed_{z}pct"
        struct = {s: ap.structural_component(residual[s][f"{z}pct"]["components"]) for s in SETS}
        rows += [
            Row(f"closed loop {z} %: peak pitch", 0.2, "deg", R("peak_pitch_deg", c)),
            Row(f"closed loop {z} %: settling to 1 arcsec after the input", 10.0, "s", R("settling_subarcsec_s", c)),
            Row(f"closed loop {z} %: residual amplitude", 1.0, "arcsec", R("residual_amplitude_arcsec", c),
                "paper: 'sub-arc-second'"),
            Row(f"closed loop {z} %: half-amplitude decay of the structural pole", 55.0 if z == 2 else 40.0, "s",
                {s: None if struct[s] is None else struct[s]["half_amplitude_s"] for s in SETS},
                "the pole of the residual that the booms carry (the residual's modal content, linear model: "
                "see 'residual' in the JSON)"),
        ]
    rows += [
        Row("closed loop: the yaw-moving closed-loop pole nearest 0.125 Hz (Table 3's gains)", 0.125, "Hz",
            {s: yaw[s]["nearest_yaw_pole_hz"] for s in SETS},
            "the paper's 0.125 Hz residual is in yaw; the vehicle is mirror-symmetric about its X-Y plane, so "
            "the pitch doublet leaves yaw at round-off (next row) whatever poles move it (the bounds list them)"),
        Row("closed loop 2 %: peak yaw in the doublet", None, "rad", {s: yaw[s]["peak_yaw_rad"] for s in SETS}),
        Row("closed loop 2 %: pitch wheel peak speed", 475.0, "rpm", R("wheel_peak_rpm", "closed_2pct"),
            "475 rpm x 0.2 kg m^2 = 9.95 N m s, not 1.66"),
        Row("closed loop 2 %: pitch wheel momentum change", 1.66, "N m s", R("wheel_momentum_change_nms", "closed_2pct"),
            "1.66 N m s / 0.2 kg m^2 = 79 rpm, not 475; the doublet alone is 0.33 x 6 = 1.98 N m s"),
    ]
    vdef = vehicles[DEFAULT]
    sweep = ap.pitch_mode_sweep(vdef, kp, kd)
    hz = [x["hz"] for x in sweep if x["hz"] is not None]
    bounds = {
        "bus_mass_for_12pct_symmetric_rise_kg": bus_mass_for_symmetric_rise(vdef, 0.12),
        **{k: v for k, v in boom_inertia_split(vdef).items()},
        "boom_inertia_about_yaw_kgm2": float(vdef.inertia_kgm2[1, 1] - vdef.params.bus_inertia_kgm2[1, 1]),
        "paper_yaw_inertia_kgm2": float(kp[1] / (2 * np.pi * ref["table4_closed_loop_pole_hz"]) ** 2),
        "inertia_for_real_pole_1p44hz_pitch_gains_kgm2": real_pole_inertia(kp[2], kd[2], 1.44),
        "inertia_for_real_pole_4p2351hz_yaw_gains_kgm2": real_pole_inertia(kp[1], kd[1], 4.2351),
        "closed_loop_pitch_mode_sweep": sweep,
        "closed_loop_pitch_mode_range_hz": [min(hz), max(hz)] if hz else None,
        "rigid_peak_pitch": rigid_peak_pitch_bound(dt, prof),
        "yaw_residual_0p125hz": yaw[DEFAULT],
        "yaw_residual_0p125hz_by_set": yaw,
        "wheel_rpm_for_1p66nms": 1.66 / 0.2 * RPM,
        "wheel_nms_for_475rpm": 475 / RPM * 0.2,
        "doublet_pulse_nms": prof.amplitude_nm * prof.pulse_s,
        "booms_at_fit_bounds": _booms_at_bounds(),
    }
    return {"rows": [r.__dict__ for r in rows], "integrated": integrated, "table4": tab4, "runs": runs,
            "residual": residual, "bounds": bounds, "default_set": DEFAULT}


def _booms_at_bounds() -> list[dict]:
    from ..physics.structure.calibration import fit_bounds_reached
    return fit_bounds_reached(node_parameters(config_dir() / "booms_calibrated.yaml", "plant")["booms"])


def bounds_sentence(b: dict) -> str:
    """The calibrated booms that sit on their fit bounds, in one sentence ('' if none)."""
    from ..physics.structure.calibration import BARE_WALL_KG_M
    at = b.get("booms_at_fit_bounds") or []
    if not at:
        return ""
    parts = [f"{x['boom']} {x['parameter']} {x['value']:.4g} at its {x['which']} {x['bound']:g}" for x in at]
    wall = any(x["parameter"] == "mass_per_length" and x["which"] == "floor" for x in at)
    return ("the calibrated booms sit on their fit bounds: " + "; ".join(parts) +
            (f" (that floor is below the bare 0.3 mm tube wall's {BARE_WALL_KG_M:g} kg/m)" if wall else "") +
            ": the fit pushes against what such a tube can be, so Table 2's columns are met to their RMS only")


def format_value(x) -> str:
    """A table cell: - for none, n/a for NaN, integers as they are, else 5 significant digits."""
    if x is None:
        return "-"
    if isinstance(x, (int, np.integer)):
        return str(x)
    if isinstance(x, float) and np.isnan(x):
        return "n/a"
    return f"{x:.5g}"


def value_cell(r: dict, set_name: str, percent: str = "%") -> str:
    """A row's value under a parameter set, with its difference to the paper's in brackets
    (none when either is missing or the paper's is 0)."""
    v = r["values"].get(set_name)
    d = ""
    if v is not None and r["paper"] not in (None, 0, 0.0) and not (isinstance(v, float) and np.isnan(v)):
        d = f" ({100 * (v / r['paper'] - 1):+.1f}{percent})"
    return format_value(v) + d


def table_text(a: dict) -> str:
    head = f"{'item':<58} {'paper':>9} {'unit':>6} | " + " | ".join(f"{s:>22}" for s in SETS)
    lines = ["Paper-consistency audit (difference to the paper in brackets)", head, "-" * len(head)]
    for r in a["rows"]:
        cells = [f"{value_cell(r, s):>22}" for s in SETS]
        lines.append(f"{r['item']:<58} {format_value(r['paper']):>9} {r['unit']:>6} | " + " | ".join(cells))
    b = a["bounds"]
    y = b["yaw_residual_0p125hz"]
    rp = b["rigid_peak_pitch"]
    lines += ["", f"Table 4 pairing ({a['default_set']} set; each pole with the project's pole of the same mode):"]
    for key in ("open_loop", "closed_loop", "experimental"):
        t = a["table4"][a["default_set"]][key]
        for r in t["pairs"]:
            lines.append(f"  {key:<12} paper {r['paper_hz']:<9.6g} ({r['identity']:<18}) -> {r['ours_hz']:.6g} Hz, {r['ours']}")
        for r in t["unmatched"]:
            lines.append(f"  {key:<12} paper {r['paper_hz']:<9.6g} ({r['identity']:<18}) -> no counterpart")
        for r in t["ours_unmatched"]:
            lines.append(f"  {key:<12} project {r['ours_hz']:.6g} Hz ({r['ours']}): not in the paper's table")
    lines += ["", "Residual oscillation after the doublet, as its modal content (linear closed loop; from 10 s after "
                  "the input; amplitude in the pitch signal):"]
    for z, res in a["residual"][a["default_set"]].items():
        for c in res["components"]:
            lines.append(f"  {z:>4}: {c['frequency_hz']:.4f} Hz, damping {c['damping']:.3f}, {c['amplitude']:8.2f} arcsec, "
                         f"half-amplitude {c['half_amplitude_s']:6.1f} s  ({c['mode']})")
        lines.append(f"  {z:>4}: recovered by a {len(res['fit'])}-component fit of the signal: " + "; ".join(
            f"{c['frequency_hz']:.4f} Hz, {c['damping']:.3f}, {c['amplitude_arcsec']:.2f} arcsec" for c in res["fit"]))
    lines += ["", "Bounds (why some numbers cannot be met by physical parameters):",
              f"  bus mass that lifts the symmetric dipole pair 12 % above its cantilever value: "
              f"{b['bus_mass_for_12pct_symmetric_rise_kg']:.2f} kg (Mars Express: ~655 kg at the MARSIS phase)",
              f"  the two dipoles carry {b['booms_about_yaw_kgm2']:.1f} kg m^2 about yaw, {b['fitted_hinge_masses_kgm2']:.1f} "
              f"of it in the fitted hinge masses (the bare tubes {b['bare_tubes_kgm2']:.1f}); the paper's gains and pole "
              f"imply {b['paper_yaw_inertia_kgm2']:.2f} kg m^2 for the whole vehicle",
              f"  Table 4's 1.44 Hz as a real pole of J s^2 + Kd s + Kp (pitch gains) needs J = "
              f"{b['inertia_for_real_pole_1p44hz_pitch_gains_kgm2']:.1f} kg m^2; its 4.2351 Hz (yaw gains) "
              f"{b['inertia_for_real_pole_4p2351hz_yaw_gains_kgm2']:.2f} kg m^2",
              f"  no rigid inertia reaches the paper's 0.2 deg with Table 3's pitch gains and this doublet: the largest "
              f"peak is {rp['max_peak_pitch_deg']:.4f} deg, at J = {rp['at_inertia_kgm2']:.0f} kg m^2",
              f"  the paper's 0.125 Hz yaw residual: at Table 3's gains the closed-loop poles in "
              f"{y['band_hz'][0]:.3f}-{y['band_hz'][1]:.3f} Hz are "
              + (", ".join(f"{b['hz']:.4f} Hz ({b['mode']})" for b in y["at_table3_gains"]) or "none")
              + f"; at the gains x{y['scales'][0]:g}-x{y['scales'][-1]:g}, {len(y['poles_in_band'])} poles fall in the band, "
              f"{sum(1 for b in y['poles_in_band'] if b['axis'] == 'yaw')} of them moving yaw; the pitch doublet's peak yaw "
              f"is {y['peak_yaw_rad']:.2g} rad (the vehicle is mirror-symmetric: no pitch torque excites yaw)",
              "  closed-loop pitch-coupled mode (pitch share > 0.5) vs Table 3 gains scaled (Kd/Kp fixed): " +
              ", ".join(f"x{x['scale']:.3g}: {x['hz']:.4f} Hz" for x in b["closed_loop_pitch_mode_sweep"][::3]
                        if x["hz"] is not None) +
              (f" (range {b['closed_loop_pitch_mode_range_hz'][0]:.4f}-{b['closed_loop_pitch_mode_range_hz'][1]:.4f} Hz)"
               if b["closed_loop_pitch_mode_range_hz"] else ""),
              f"  wheel: 1.66 N m s = {b['wheel_rpm_for_1p66nms']:.1f} rpm; 475 rpm = "
              f"{b['wheel_nms_for_475rpm']:.2f} N m s; doublet pulse = {b['doublet_pulse_nms']:.2f} N m s",
              *([f"  {bounds_sentence(b)}"] if bounds_sentence(b) else [])]
    return "\n".join(lines)


def markdown(a: dict) -> str:
    """The audit as Markdown: the table of every number under every set, then the pairing,
    the residual's modal content and the bounds (as ``marsis audit`` prints them)."""
    head = "| item | paper | unit | " + " | ".join(SETS) + " |"
    lines = [head, "|---|---|---|" + "---|" * len(SETS)]
    for r in a["rows"]:
        cells = [value_cell(r, s, " %") for s in SETS]
        paper = "- (target 0)" if r["paper"] == 0.0 and r["unit"] == "%" else format_value(r["paper"])
        lines.append(f"| {r['item']} | {paper} | {r['unit']} | " + " | ".join(cells) + " |")
    text = table_text(a)
    rest = text[text.index("Table 4 pairing"):]
    return "\n".join(lines) + "\n\n```\n" + rest + "\n```\n"


def cmd_audit(a) -> int:
    res = audit()
    if a.json:
        Path(a.json).write_text(json.dumps(res, indent=1, default=float))
        print(f"wrote {a.json}")
    if getattr(a, "markdown", None):
        Path(a.markdown).write_text(markdown(res))
        print(f"wrote {a.markdown}")
    print(table_text(res))
    return 0
