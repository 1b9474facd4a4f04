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

from ..params import PARAMETER_SETS, config_dir, node_parameters, plant_parameters
from ..physics.disturbance import TorqueProfile
from ..physics.plant_model import PlantModel
from ..physics.simulate import simulate
from ..physics.structure.report import reference
from ..physics.vehicle.model import Vehicle, load_vehicle, with_bus
from ..physics.vehicle.modes import free_free_eigen, vehicle_modes
from ..physics.vehicle.statespace import closed_loop, pd_gain, poles, state_space
from .metrics import ARCSEC_RAD, fit_damped_sine, settling_time, settling_time_p2p

SETS = tuple(PARAMETER_SETS)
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
    fit = fit_damped_sine(r.t[late], pitch[late])
    return {"peak_pitch_deg": float(np.rad2deg(np.abs(pitch).max())),
            "settling_subarcsec_s": settling_time(r.t, pitch, t_end_input, ARCSEC_RAD, center=0.0),
            "residual_hz": fit.frequency_hz, "residual_damping": fit.damping,
            "residual_amplitude_arcsec": float(np.abs(pitch[late]).max() / ARCSEC_RAD),
            "half_amplitude_s": fit.half_amplitude_s,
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


def closed_loop_pitch_mode_sweep(v: Vehicle, scales=np.logspace(-1, 2, 13)) -> list[tuple[float, float]]:
    """Frequency of the closed-loop pitch-coupled flexible mode with Table 3's pitch gains
    scaled (Kd/Kp fixed): how high can a PD loop push it?"""
    kp, kd = gains()
    lin = state_space(v)
    out = []
    f_ol = next(m.frequency_hz for m in vehicle_modes(v, 12) if m.bus_axis == "pitch")
    for s in scales:
        cl = closed_loop(lin, pd_gain(lin, kp * s, kd * s, v.wheel_axes))
        # modes the loop does not touch keep the structural damping exactly: skip them
        cand = [p.frequency_hz for p in poles(cl) if 0.06 < p.frequency_hz < 0.3 and p.damping < 0.9
                and abs(p.damping - v.params.damping_ratio) > 1e-4]
        out.append((float(s), float(min(cand, key=lambda f: abs(f - f_ol)))))
    return out


# ---- the whole audit -----------------------------------------------------------------------
@dataclass
class Row:
    item: str
    paper: float | None
    unit: str
    values: dict
    note: str = ""


def audit(dt: float = 0.1, duration_s: float = 100.0) -> dict:
    ref = reference()
    t2 = ref["table2_frequencies_hz"]
    t4 = ref["table4"]
    prof = doublet()
    t_end = prof.start_s + 2 * prof.pulse_s
    kp, kd = gains()
    rows: list[Row] = []
    integrated, closed, runs, vehicles = {}, {}, {}, {}
    for s in SETS:
        v = vehicles[s] = load_vehicle(s)
        f, _ = free_free_eigen(v, 29)
        integrated[s] = f.tolist()
        lin = state_space(v)
        cl = poles(closed_loop(lin, pd_gain(lin, kp, kd, v.wheel_axes)))
        closed[s] = [p.frequency_hz for p in cl]
        runs[s] = {"open_2pct": open_loop_metrics(nonlinear_open_loop_run(s, dt, duration_s, prof, 0.02), t_end)}
        for z in (0.02, 0.05):
            r = linear_closed_loop_run(load_vehicle(s, z), dt, duration_s, prof)
            runs[s][f"closed_{int(round(100 * z))}pct"] = closed_loop_metrics(r, t_end)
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
                        {s: integrated[s][i] for s in SETS}))
    rows.append(Row("Table 2 integrated, RMS error over modes 10-29", 0.0, "%",
                    {s: 100 * float(np.sqrt(np.mean((np.array(integrated[s][9:]) / ti[9:] - 1) ** 2)))
                     for s in SETS}))
    for i, m in enumerate(t4["mode"]):
        if t4["open_loop"][i]:
            rows.append(Row(f"Table 4 open-loop pole, mode {m}", t4["open_loop"][i], "Hz",
                            {s: integrated[s][m - 1] for s in SETS}))
    for i, m in enumerate(t4["mode"]):
        rows.append(Row(f"Table 4 closed-loop pole, mode {m}", t4["closed_loop"][i], "Hz",
                        {s: closed[s][i] if i < len(closed[s]) else None for s in SETS},
                        "k-th lowest closed-loop natural frequency"))
    ol = [i for i, f in enumerate(t4["open_loop"]) if f]
    rms = lambda pairs: 100 * float(np.sqrt(np.mean([(a / b - 1) ** 2 for a, b in pairs])))  # noqa: E731
    rows.append(Row("Table 4 open-loop poles, RMS error", 0.0, "%",
                    {s: rms([(integrated[s][t4["mode"][i] - 1], t4["open_loop"][i]) for i in ol]) for s in SETS}))
    rows.append(Row("Table 4 closed-loop poles, RMS error", 0.0, "%",
                    {s: rms(list(zip(closed[s][:7], t4["closed_loop"]))) for s in SETS}))
    for i, m in enumerate(t4["mode"]):
        if t4["experimental"][i]:
            rows.append(Row(f"Table 4 experimental, mode {m}", t4["experimental"][i], "Hz",
                            {s: integrated[s][m - 1] for s in SETS}, "measured: outranks the model"))
    R = lambda key, case: {s: runs[s][case][key] for s in SETS}  # noqa: E731
    rows += [
        Row("open loop: bus oscillation (2 %)", 0.0835, "Hz", R("bus_oscillation_hz", "open_2pct"),
            "measured with the loops open; nonlinear plant, damped-sine fit"),
        Row("open loop: peak roll/yaw", 0.0, "deg", R("peak_roll_yaw_deg", "open_2pct"), "'essentially unaffected'"),
        Row("open loop: pitch after the doublet (a step)", None, "deg", R("final_pitch_deg", "open_2pct")),
        Row("open loop: settling to 0.002 deg p-p (2 %)", 77.0, "s", R("settling_0p002deg_p2p_s", "open_2pct"),
            "after the input ends; extrapolated from the fitted decay where the 100 s run ends first"),
    ]
    for z in (2, 5):
        c = f"closed_{z}pct"
        rows += [
            Row(f"closed loop {z} %: peak pitch", 0.2, "deg", R("peak_pitch_deg", c)),
            Row(f"closed loop {z} %: settling to 1 arcsec after the input", 10.0, "s", R("settling_subarcsec_s", c)),
            Row(f"closed loop {z} %: residual oscillation", 0.125, "Hz", R("residual_hz", c)),
            Row(f"closed loop {z} %: residual amplitude", 1.0, "arcsec", R("residual_amplitude_arcsec", c),
                "paper: 'sub-arc-second'"),
            Row(f"closed loop {z} %: half-amplitude decay", 55.0 if z == 2 else 40.0, "s", R("half_amplitude_s", c)),
        ]
    rows += [
        Row("closed loop 2 %: pitch wheel peak speed", 475.0, "rpm", R("wheel_peak_rpm", "closed_2pct"),
            "475 rpm x 0.2 kg m^2 = 9.95 N m s, not 1.66"),
        Row("closed loop 2 %: pitch wheel momentum change", 1.66, "N m s", R("wheel_momentum_change_nms", "closed_2pct"),
            "1.66 N m s / 0.2 kg m^2 = 79 rpm, not 475; the doublet alone is 0.33 x 6 = 1.98 N m s"),
    ]
    vphys = vehicles["physical"]
    bounds = {
        "bus_mass_for_12pct_symmetric_rise_kg": bus_mass_for_symmetric_rise(vphys, 0.12),
        "boom_inertia_about_yaw_kgm2": float(vphys.inertia_kgm2[1, 1] - vphys.params.bus_inertia_kgm2[1, 1]),
        "paper_yaw_inertia_kgm2": float(kp[1] / (2 * np.pi * ref["table4_closed_loop_pole_hz"]) ** 2),
        "inertia_for_real_pole_1p44hz_pitch_gains_kgm2": real_pole_inertia(kp[2], kd[2], 1.44),
        "inertia_for_real_pole_4p2351hz_yaw_gains_kgm2": real_pole_inertia(kp[1], kd[1], 4.2351),
        "closed_loop_pitch_mode_vs_gain_scale_hz": closed_loop_pitch_mode_sweep(vphys),
        "wheel_rpm_for_1p66nms": 1.66 / 0.2 * RPM,
        "wheel_nms_for_475rpm": 475 / RPM * 0.2,
        "doublet_pulse_nms": prof.amplitude_nm * prof.pulse_s,
    }
    return {"rows": [r.__dict__ for r in rows], "integrated": integrated, "closed_loop": closed,
            "runs": runs, "bounds": bounds}


def format_value(x) -> str:
    """A table cell: - for none, n/a for NaN, integers as they are, else 5 significant digits."""
    if x is None:
        return "-"
    if isinstance(x, (int, np.integer)):
        return str(x)
    if isinstance(x, float) and np.isnan(x):
        return "n/a"
    return f"{x:.5g}"


def table_text(a: dict) -> str:
    head = f"{'item':<58} {'paper':>9} {'unit':>6} | " + " | ".join(f"{s:>22}" for s in SETS)
    lines = ["Paper-consistency audit (difference to the paper in brackets)", head, "-" * len(head)]
    for r in a["rows"]:
        cells = []
        for s in SETS:
            v = r["values"].get(s)
            d = ""
            if v is not None and r["paper"] not in (None, 0, 0.0) and not (isinstance(v, float) and np.isnan(v)):
                d = f" ({100 * (v / r['paper'] - 1):+.1f}%)"
            cells.append(f"{format_value(v) + d:>22}")
        lines.append(f"{r['item']:<58} {format_value(r['paper']):>9} {r['unit']:>6} | " + " | ".join(cells))
    b = a["bounds"]
    lines += ["", "Bounds (why some numbers cannot be met by physical parameters):",
              f"  bus mass that lifts the symmetric dipole pair 12 % above its cantilever value: "
              f"{b['bus_mass_for_12pct_symmetric_rise_kg']:.2f} kg (Mars Express: ~1000 kg)",
              f"  the two dipoles alone carry {b['boom_inertia_about_yaw_kgm2']:.1f} kg m^2 about yaw; "
              f"the paper's gains and pole imply {b['paper_yaw_inertia_kgm2']:.2f} kg m^2 for the whole vehicle",
              f"  Table 4's 1.44 Hz as a real pole of J s^2 + Kd s + Kp (pitch gains) needs J = "
              f"{b['inertia_for_real_pole_1p44hz_pitch_gains_kgm2']:.1f} kg m^2; its 4.2351 Hz (yaw gains) "
              f"{b['inertia_for_real_pole_4p2351hz_yaw_gains_kgm2']:.2f} kg m^2",
              "  closed-loop pitch-coupled mode vs Table 3 gains scaled (Kd/Kp fixed): " +
              ", ".join(f"x{s:.3g}: {f:.4f} Hz" for s, f in b["closed_loop_pitch_mode_vs_gain_scale_hz"][::3]),
              f"  wheel: 1.66 N m s = {b['wheel_rpm_for_1p66nms']:.1f} rpm; 475 rpm = "
              f"{b['wheel_nms_for_475rpm']:.2f} N m s; doublet pulse = {b['doublet_pulse_nms']:.2f} N m s"]
    return "\n".join(lines)


def cmd_audit(a) -> int:
    res = audit()
    if a.json:
        Path(a.json).write_text(json.dumps(res, indent=1, default=float))
        print(f"wrote {a.json}")
    print(table_text(res))
    return 0
