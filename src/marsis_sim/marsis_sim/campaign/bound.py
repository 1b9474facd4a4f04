"""The physical limit of a disturbance's effect, for the linear closed loop (no ROS imports).

Over piecewise-constant torque profiles ``tau(t) = a L_i`` on the intervals of a ``piecewise``
disturbance (``|L_i| <= 1``: the amplitude bounds the torque; ``sum L_i = 0``: zero net
momentum, as the paper's doublet), an output of the sampled linear closed loop at step k is
``y_k = a sum_i G[k, i] L_i`` (``G``: its response to a unit level on interval i). The largest
``|y_k|`` any such profile can cause is, for each k, a linear program over the box (and the
zero-sum plane), maximised over k and both signs. Without the zero-sum constraint it is
``a max_k sum_i |G[k, i]|``, reached by the bang-bang profile ``L_i = sign(G[k, i])``.

The limit is solved at the scenario's control period (``levels_at_step``: one level per step
over the profile's span), since the wheels can change torque every period: a profile on
coarser intervals (the search's) is one such profile, so its own program's value (``bound``
over ``levels``) is at most the limit, and the limit is what a search is judged against.

The loop is :func:`~..physics.vehicle.statespace.closed_loop`, sampled with a zero-order hold
at the scenario's step (the command of step k from the state at t_k, as the lock-step loop),
with the flight software's PD gains and the disturbance through the wheels as the
disturbance node routes it; its input sequence is the profile evaluated at each step's
sample time, as the node evaluates it. The orbit (rate, gravity gradient) is left out, as in
the paper's linear model.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class Bound:
    output: str                 # "pitch" (deg) or the tip of a boom (m)
    bound: float                # the largest |y| any admissible profile gives (zero-sum if asked)
    bound_box: float            # the same without the zero-sum constraint
    at_step: int
    levels: np.ndarray          # the profile that reaches ``bound``
    levels_box: np.ndarray      # the bang-bang profile that reaches ``bound_box``
    doublet: float              # the paper's doublet (first half +1, second half -1), same output
    norm_upper: float | None = None   # tip outputs: an upper bound on the deflection's norm
    # the same programs with one level per control period over the profile's span (the limit)
    step_s: float | None = None
    bound_step: float | None = None       # zero-sum, one level per control period
    bound_box_step: float | None = None
    levels_step: np.ndarray | None = None       # the profile that reaches ``bound_step``
    levels_box_step: np.ndarray | None = None

    def limit(self, zero_sum: bool) -> float:
        """The physical limit: at the control period where it was solved, else over the levels."""
        if self.bound_step is not None:
            return self.bound_step if zero_sum else self.bound_box_step
        return self.bound if zero_sum else self.bound_box


def at_control_period(prof, step_s: float):
    """The profile's span as one level per control period (its levels repeated), or None when
    its intervals are not whole control periods."""
    from ..physics.disturbance import TorqueProfile
    k = prof.pulse_s / step_s
    if abs(k - round(k)) > 1e-9 or round(k) < 1:
        return None
    k = int(round(k))
    return TorqueProfile(prof.kind, prof.axis_body, prof.amplitude_nm, prof.start_s, step_s, route=prof.route,
                         levels=tuple(x for x in prof.levels for _ in range(k)))


def response_matrix(sc, output: str, per_step: bool = False) -> tuple[np.ndarray, float, np.ndarray]:
    """``(G (steps + 1, levels), amplitude [N m], t [s])`` of a checked scenario with a
    ``piecewise`` disturbance: ``output`` "pitch" [deg] or ``tip:<boom>:<axis index>`` [m];
    ``per_step``: one level per control period over the profile's span."""
    from ..scenario.derived import plant_parameters
    from ..physics.disturbance import TorqueProfile, sample_time_s, stamp_parts
    from ..physics.vehicle.model import Vehicle, VehicleParams
    from ..physics.vehicle.statespace import closed_loop, pd_gain, state_space
    prof = TorqueProfile.from_dict(sc.merged["disturbance"])
    if prof.kind != "piecewise":
        raise ValueError(f"the linear-program bound needs a piecewise disturbance, the scenario has {prof.kind!r}")
    if per_step:
        prof = at_control_period(prof, sc.step_s)
        if prof is None:
            raise ValueError("the profile's intervals are not whole control periods")
    pp = plant_parameters(sc)
    v = Vehicle(VehicleParams.from_dict(pp))
    lin = state_space(v)
    g = _adcs_gains(sc)
    sysd = closed_loop(lin, pd_gain(lin, g[0], g[1], v.wheel_axes), sc.step_s)
    A, B, C = (np.asarray(x) for x in (sysd.A, sysd.B, sysd.C))
    n = int(round(sc.duration_s / sc.step_s))
    t0 = float((sc.merged["plant"].get("plant") or {}).get("t_start_s", 0.0))
    times = [sample_time_s(*stamp_parts(t0 + k * sc.step_s), sc.step_s) for k in range(n)]
    P = np.linalg.pinv(v.wheel_axes)
    row = _output_row(lin, v, output)
    N = len(prof.levels)
    G = np.zeros((n + 1, N))
    units = [TorqueProfile(prof.kind, prof.axis_body, 1.0, prof.start_s, prof.pulse_s, route=prof.route,
                           levels=tuple(1.0 if j == i else 0.0 for j in range(N))) for i in range(N)]
    X = np.zeros((A.shape[0], N))                # every unit level's state, side by side
    for k in range(n):
        D = np.column_stack([u.torque_body_nm(times[k]) for u in units])      # 3 x N
        U = np.zeros((B.shape[1], N))
        if prof.route == "wheels":
            U[:lin.n_wheels] = -P @ D
        else:
            U[lin.n_wheels:lin.n_wheels + 3] = D
        X = A @ X + B @ U
        G[k + 1] = C[row] @ X
    scale = np.rad2deg(1.0) if output == "pitch" else 1.0
    return G * scale, float(abs(prof.amplitude_nm)), t0 + np.arange(n + 1) * sc.step_s


def _adcs_gains(sc) -> tuple[np.ndarray, np.ndarray]:
    node = "adcs" if "adcs" in sc.merged else None
    if node is None:
        raise ValueError("the linear-program bound needs the shipped flight software (an 'adcs' node) for its gains")
    gains = sc.merged[node]["gains"]
    axes = ("roll", "yaw", "pitch")            # body X, Y, Z
    return (np.array([gains[a]["kp_nm_per_rad"] for a in axes]), np.array([gains[a]["kd_nms_per_rad"] for a in axes]))


def _output_row(lin, v, output: str) -> int:
    names = list(lin.sys.output_labels)
    if output == "pitch":
        return names.index("theta_z")           # pitch is the rotation about body Z
    _, boom, axis = output.split(":")
    return names.index(f"tip_{boom}_{'xyz'[int(axis)]}")


def lp_max(g: np.ndarray, zero_sum: bool) -> tuple[float, np.ndarray]:
    """``max g . L`` over ``-1 <= L <= 1`` (and ``sum L = 0``), by scipy's ``linprog`` (HiGHS)."""
    from scipy.optimize import linprog
    N = g.size
    res = linprog(-g, A_eq=np.ones((1, N)) if zero_sum else None, b_eq=[0.0] if zero_sum else None,
                  bounds=[(-1.0, 1.0)] * N, method="highs")
    if res.status != 0:
        raise RuntimeError(f"the linear program failed: {res.message}")
    return float(-res.fun), np.asarray(res.x)


def bound_of(G: np.ndarray, amplitude: float, zero_sum: bool) -> tuple[float, int, np.ndarray]:
    """The largest ``|a G[k] . L|`` over k, both signs and the admissible L; each step's box
    value ``a sum |G[k]|`` bounds its program from above, so only the steps whose box value
    exceeds the best program found so far are solved."""
    box = amplitude * np.abs(G).sum(axis=1)
    best, k_best, L_best = 0.0, 0, np.zeros(G.shape[1])
    for k in np.argsort(-box):
        if box[k] <= best:
            break
        for sgn in (1.0, -1.0):
            val, L = lp_max(sgn * G[k], zero_sum)
            if amplitude * val > best:
                best, k_best, L_best = amplitude * val, int(k), sgn * L
    return best, k_best, L_best


def disturbance_bound(sc, output: str, zero_sum: bool = True, per_step: bool = True) -> Bound:
    """The physical limit of ``output`` (``pitch``, or ``tip:<boom>`` for a boom's tip: the
    largest of its three components, with an upper bound on the norm) for the scenario ``sc``:
    over the profile's own levels, and (``per_step``, where its intervals are whole control
    periods) over one level per control period, the limit."""
    if output.startswith("tip:"):
        parts = [(response_matrix(sc, f"{output}:{i}")) for i in range(3)]
        per = [bound_of(G, a, zero_sum) for G, a, _ in parts]
        i = int(np.argmax([p[0] for p in per]))
        G, a, _ = parts[i]
        box, kb, _ = bound_of(G, a, False)
        doublet = _doublet(G, a)
        b = Bound(f"{output}:{'xyz'[i]}", per[i][0], box, per[i][1], per[i][2], np.sign(G[kb]), doublet,
                  float(np.sqrt(sum(p[0] ** 2 for p in per))))
        row = f"{output}:{i}"
    else:
        G, a, _ = response_matrix(sc, output)
        bz, k, L = bound_of(G, a, zero_sum)
        box, kb, _ = bound_of(G, a, False)
        b = Bound(output, bz, box, k, L, np.sign(G[kb]), _doublet(G, a))
        row = output
    from ..physics.disturbance import TorqueProfile
    if per_step and at_control_period(TorqueProfile.from_dict(sc.merged["disturbance"]), sc.step_s) is not None:
        Gs, a, _ = response_matrix(sc, row, per_step=True)
        b.step_s = sc.step_s
        b.bound_step, _, b.levels_step = bound_of(Gs, a, zero_sum)
        b.bound_box_step, kb, _ = bound_of(Gs, a, False)
        b.levels_box_step = np.sign(Gs[kb])
    return b


def _doublet(G: np.ndarray, a: float) -> float:
    """The linear loop's peak |y| for the doublet on these intervals (+1 then -1 halves)."""
    N = G.shape[1]
    L = np.where(np.arange(N) < N // 2, 1.0, -1.0) if N % 2 == 0 else np.zeros(N)
    return float(a * np.abs(G @ L).max())
