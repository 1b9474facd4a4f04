"""The audit's pole-level comparisons, each like with like (no ROS imports):

* Table 4's poles paired with the project's by mode identity (the axis a pole moves and its
  boom shape), not by rank: :data:`PAPER_CLOSED_LOOP`, :data:`PAPER_OPEN_LOOP` say what each of
  the paper's poles is, and why;
* the closed loop's residual oscillation as its modal content (each pole's frequency,
  damping, amplitude in the pitch signal and half-amplitude time), from the linear model,
  and recovered from a signal by a multi-component fit;
* the paper's 0.125 Hz yaw residual, computed where it could be;
* the closed-loop pitch-coupled mode against the gain scale, selected by its pitch share.
"""
from __future__ import annotations

import numpy as np

from ..physics.vehicle.model import Vehicle
from ..physics.vehicle.modes import vehicle_modes
from ..physics.vehicle.pole_modes import PoleMode, pair_by_identity, pole_modes
from ..physics.vehicle.statespace import closed_loop, pd_gain, state_space
from .metrics import ARCSEC_RAD

def _dip(plane: str, symmetry: str) -> dict:
    return {"kind": "flexible", "boom": "dipole", "plane": plane, "symmetry": symmetry}


#: The paper's poles, what each is. The integrated vehicle's first flexible modes are the two
#: dipoles' first bending, in pairs: in each plane the symmetric mode (the tips move together:
#: the bus translates) and the antisymmetric one (they move opposite: the bus turns, which
#: lifts it a little); the first pair in the plane of the softer root spring (K_rz, about
#: pitch: X-Y), as the booms' own first mode (0.0747 Hz, Table 2) is.
#: Table 4's closed-loop column is in ascending order, not in the rows of the open-loop column:
#: the first pair (open loop 0.083576/0.083622) appears at 0.083560/0.083605, nearly unmoved, the
#: second at 0.092141/0.092277. 0.059197 Hz is the rigid attitude pole that Table 3's roll
#: (= pitch) gains give J = 1230.9 kg m^2 with (the yaw gains would need 341.9 kg m^2, less
#: than the dipoles alone), about roll as the project's sets derive it; 1.44 and 4.2351 Hz are
#: real (overdamped) poles. The experimental values stand in the first pair's rows.
PAPER_CLOSED_LOOP = [(0.059197, {"kind": "rigid", "axis": "roll"}),
                     (0.083560, _dip("XY", "symmetric")), (0.083605, _dip("XY", "antisymmetric")),
                     (0.092141, _dip("XZ", "symmetric")), (0.092277, _dip("XZ", "antisymmetric")),
                     (1.4400, {"kind": "real"}), (4.2351, {"kind": "real"})]
PAPER_OPEN_LOOP = [(0.083576, _dip("XY", "symmetric")), (0.083622, _dip("XY", "antisymmetric")),
                   (0.092160, _dip("XZ", "symmetric")), (0.092296, _dip("XZ", "antisymmetric"))]
PAPER_EXPERIMENTAL = [(0.0780, _dip("XY", "symmetric")), (0.0810, _dip("XY", "antisymmetric"))]
FIRST_BENDING_HZ = 0.2           # the dipoles' first bending (0.075-0.081 Hz); the second is at 0.46 Hz


def matches(m, ident: dict) -> bool:
    """Whether a project mode (:class:`PoleMode` or ``VehicleMode``) has the identity; a
    dipole identity is the first bending, whether the pole is labelled flexible or (a hybrid
    with a light bus's rotation) rigid."""
    if ident.get("boom") == "dipole":
        return (m.kind in ("flexible", "rigid") and len(m.booms) == 2 and all(b.startswith("dipole") for b in m.booms)
                and m.plane == ident["plane"] and m.symmetry == ident["symmetry"]
                and getattr(m, "boom_mode_hz", 0.0) < FIRST_BENDING_HZ)
    if m.kind != ident["kind"]:
        return False
    if "axis" in ident:
        return getattr(m, "axis", getattr(m, "bus_axis", "-")) == ident["axis"]
    return True


def _order(o, ident: dict | None = None):
    """Among candidates of a dipole identity: the one that is most the boom's (least bus), then
    the lowest; of any other: the lowest."""
    if ident is not None and ident.get("boom") != "dipole":
        return (0.0, o.frequency_hz)
    return (getattr(o, "bus_share", 0.0), o.frequency_hz)


def ident_label(ident: dict) -> str:
    if ident["kind"] == "rigid":
        return f"rigid {ident['axis']}"
    if ident["kind"] == "real":
        return "real pole"
    return f"dipoles {ident['symmetry']}, {ident['plane']}"


def closed_loop_modes(v: Vehicle, kp, kd, scale: float = 1.0) -> list[PoleMode]:
    lin = state_space(v)
    return pole_modes(closed_loop(lin, pd_gain(lin, kp * scale, kd * scale, v.wheel_axes)), v, lin.n_modes)


def pairing(paper: list, ours: list) -> dict:
    """The paper's poles paired with ours by identity: every pair, the paper's without a
    counterpart, ours without one, and the RMS relative difference over the pairs [%]."""
    pairs, unmatched, rest = pair_by_identity(paper, ours, matches, _order)
    rows = [{"paper_hz": p, "identity": ident_label(i), "ours_hz": o.frequency_hz, "ours": o.label(),
             "damping": getattr(o, "damping", None)} for p, i, o in pairs]
    rms = 100 * float(np.sqrt(np.mean([(r["ours_hz"] / r["paper_hz"] - 1) ** 2 for r in rows]))) if rows else None
    return {"pairs": rows, "unmatched": [{"paper_hz": p, "identity": ident_label(i)} for p, i in unmatched],
            "ours_unmatched": [{"ours_hz": o.frequency_hz, "ours": o.label(), "damping": getattr(o, "damping", None)}
                               for o in rest], "rms_pct": rms}


def table4(v: Vehicle, kp, kd) -> dict:
    """Table 4 against the vehicle ``v``, every pole paired by identity."""
    cl = [p for p in closed_loop_modes(v, kp, kd) if p.frequency_hz < 10.0]
    ol = [m for m in vehicle_modes(v, 12) if m.kind == "flexible"]
    # ours without a counterpart: only those in the range the paper's table covers
    closed = pairing(PAPER_CLOSED_LOOP, cl)
    closed["ours_unmatched"] = [o for o in closed["ours_unmatched"] if o["ours_hz"] < 0.1]
    opened = pairing(PAPER_OPEN_LOOP, ol)
    opened["ours_unmatched"] = [o for o in opened["ours_unmatched"] if o["ours_hz"] < 0.1]
    exp = pairing(PAPER_EXPERIMENTAL, ol)
    exp["ours_unmatched"] = []
    return {"closed_loop": closed, "open_loop": opened, "experimental": exp,
            "real_poles": [p.frequency_hz for p in cl if p.kind == "real"],
            "rigid_poles": [{"hz": p.frequency_hz, "damping": p.damping, "axis": p.axis} for p in cl if p.kind == "rigid"]}


# ---- the residual oscillation's modal content ---------------------------------------------
def residual_components(sysd, dt: float, x0: np.ndarray, output_row: int, min_share: float = 0.001,
                        scale: float = 1.0) -> list[dict]:
    """The free response ``y_k = C A^k x0`` of a sampled system as its modes: for each
    eigenvalue pair, its frequency, damping, amplitude (``scale`` x |2 c|) and half-amplitude
    time; those above ``min_share`` of the largest, by amplitude."""
    A, C = np.asarray(sysd.A), np.asarray(sysd.C)[output_row]
    z, V = np.linalg.eig(A)
    a = np.linalg.solve(V, x0)
    out = []
    for i, zi in enumerate(z):
        if zi.imag < -1e-14:
            continue
        s = np.log(zi) / dt
        wn = abs(s)
        if wn < 1e-9:
            continue
        c = complex(C @ V[:, i] * a[i])
        amp = abs(c) * (2.0 if abs(zi.imag) > 1e-14 else 1.0) * scale
        zeta = float(-s.real / wn)
        out.append({"frequency_hz": float(wn / (2 * np.pi)), "damping": zeta, "amplitude": amp,
                    "half_amplitude_s": float(np.log(2) / (zeta * wn)) if zeta > 0 else float("inf"),
                    # y(t) = 2 Re(c e^{s t}) (or c e^{s t} for a real pole), t from the start of x0
                    "c": [c.real * scale, c.imag * scale], "s": [s.real, s.imag], "pair": bool(abs(zi.imag) > 1e-14)})
    big = max((c["amplitude"] for c in out), default=0.0)
    return sorted([c for c in out if c["amplitude"] >= min_share * big], key=lambda c: -c["amplitude"])


def linear_residual(v: Vehicle, kp, kd, dt: float, duration_s: float, profile, t_from: float) -> dict:
    """The sampled linear closed loop's pitch after ``t_from`` [s] (its state then, driven by
    ``profile`` through the wheels before): its modal content (amplitudes in arcsec), each
    component named by the continuous pole it is, and the signal itself."""
    import control
    lin = state_space(v)
    sysd = closed_loop(lin, pd_gain(lin, kp, kd, v.wheel_axes), dt)
    n = int(round(duration_s / dt))
    k0 = int(round(t_from / dt))
    P = np.linalg.pinv(v.wheel_axes)
    U = np.zeros((sysd.ninputs, n + 1))
    for k in range(n):
        U[:lin.n_wheels, k] = -P @ profile.torque_body_nm(k * dt + 0.5 * dt)
    res = control.forced_response(sysd, np.arange(n + 1) * dt, U, return_x=True)
    row = list(lin.sys.output_labels).index("theta_z")
    comps = residual_components(sysd, dt, res.states[:, k0], row, scale=1.0 / ARCSEC_RAD)
    cont = closed_loop_modes(v, kp, kd)
    for c in comps:
        near = min(cont, key=lambda p: abs(p.frequency_hz - c["frequency_hz"]) + abs(p.damping - c["damping"]))
        c["mode"] = near.label()
        c["boom_share"] = 1.0 - near.bus_share
        c["structural"] = c["boom_share"] > 0.05
    t = np.arange(k0, n + 1) * dt
    return {"components": comps, "t_s": t, "pitch_rad": np.asarray(res.outputs[row, k0:])}


def component_signal(comps: list[dict], t_s: np.ndarray) -> np.ndarray:
    """The sum of components at times ``t_s`` [s] from their start (in their ``scale``)."""
    y = np.zeros(len(t_s))
    for c in comps:
        v = complex(*c["c"]) * np.exp(complex(*c["s"]) * np.asarray(t_s))
        y += (2.0 if c["pair"] else 1.0) * v.real
    return y


def structural_component(comps: list[dict]) -> dict | None:
    """The component that carries the structure: of those at least a tenth of the largest in
    the signal and whose pole's motion is at least 5 % the booms', the one most the booms'."""
    big = max((c["amplitude"] for c in comps), default=0.0)
    s = [c for c in comps if c.get("structural") and c["amplitude"] >= 0.1 * big]
    return max(s, key=lambda c: c["boom_share"]) if s else None


# ---- the paper's 0.125 Hz yaw residual ----------------------------------------------------
def yaw_residual_statement(v: Vehicle, kp, kd, peak_yaw_rad: float, f_hz: float = 0.125, width: float = 0.2,
                           scales=np.logspace(-1, 2, 13)) -> dict:
    """The paper's 0.125 Hz residual is in yaw: the closed-loop poles within ``width`` of
    ``f_hz`` at Table 3's gains scaled by each of ``scales``, with the axis each moves, and
    the doublet's peak yaw (a mirror-symmetric vehicle leaves yaw alone under a pitch torque)."""
    lo, hi = f_hz * (1 - width), f_hz * (1 + width)
    band = []
    for s in scales:
        for p in closed_loop_modes(v, kp, kd, s):
            if lo <= p.frequency_hz <= hi:
                band.append({"scale": float(s), "hz": p.frequency_hz, "mode": p.label(), "axis": p.axis})
    nominal = [b for b in band if abs(b["scale"] - 1.0) < 1e-9]
    yaw = [p for p in closed_loop_modes(v, kp, kd, 1.0) if p.axis == "yaw"]
    near = min(yaw, key=lambda p: abs(p.frequency_hz - f_hz)) if yaw else None
    return {"band_hz": [lo, hi], "nearest_yaw_pole_hz": None if near is None else near.frequency_hz,
            "nearest_yaw_pole_mode": None if near is None else near.label(), "scales": [float(s) for s in scales], "poles_in_band": band,
            "at_table3_gains": nominal, "yaw_poles_at_table3_gains": [b for b in nominal if b["axis"] == "yaw"],
            "peak_yaw_rad": float(peak_yaw_rad)}


def pitch_mode_sweep(v: Vehicle, kp, kd, scales=np.logspace(-1, 2, 13)) -> list[dict]:
    """The closed-loop pitch-coupled flexible mode at Table 3's gains scaled (Kd/Kp fixed):
    the pole of the dipoles' antisymmetric first bending in the X-Y plane whose bus rotation is
    mostly pitch (pitch share above one half), the most flexible of them (a light bus's rotation
    and that mode share two poles)."""
    ident = _dip("XY", "antisymmetric")
    out = []
    for s in scales:
        ps = [p for p in closed_loop_modes(v, kp, kd, s) if matches(p, ident) and p.pitch_share > 0.5]
        p = min(ps, key=lambda q: _order(q, ident)) if ps else None
        out.append({"scale": float(s), "hz": None if p is None else p.frequency_hz,
                    "damping": None if p is None else p.damping,
                    "pitch_share": None if p is None else p.pitch_share, "mode": None if p is None else p.label()})
    return out
