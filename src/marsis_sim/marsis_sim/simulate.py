"""The lock-step loop in one process, without ROS: plant, disturbance, faults and a controller
called in the same order and with the same holds as the nodes use.

Step k: the plant's outputs at ``t_k`` go to the controller (through the fault injection's
sensed attitude, when there is one), which returns the wheel motor torques for
``[t_k, t_k + dt)``; the fault injection's command path and the plant's command rules
(:class:`marsis_sim.command_gate.CommandGate`) decide what the plant applies; the disturbance is
the profile's value at ``t_k + dt/2`` (the disturbance node's convention, from ``t_k`` in
whole nanoseconds as the state message stamps it); the plant integrates to ``t_{k+1}``. Every
event the nodes would publish (the plant's, the fault node's) is collected with its step.
Used by campaigns, the benchmarks, the tests and the audit; a controller is any callable, so
that the flight software (which this package does not import) is plugged in by the caller.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from .physics.disturbance import ProfileBatch, TorqueProfile, sample_time_s, stamp_parts
from .physics.plant_model import PlantModel, PlantOutputs

Controller = Callable[[PlantOutputs], np.ndarray]
WARN = 1                                 # marsis_msgs/Event.WARN


@dataclass
class Trajectory:
    """Samples at ``t_k``, k = 0..n (SI units; angles relative to LVLH, Z-X-Y sequence)."""

    t_s: np.ndarray
    euler_rad: np.ndarray                 # (n+1) x 3: roll, pitch, yaw
    omega_body_mci_rad_s: np.ndarray      # (n+1) x 3
    wheel_speed_rad_s: np.ndarray         # (n+1) x N
    wheel_momentum_nms: np.ndarray        # (n+1) x N, relative spin momentum
    tip_deflection_body_m: np.ndarray     # (n+1) x booms x 3
    modal_coordinates: np.ndarray         # (n+1) x modes
    disturbance_nm: np.ndarray            # n x 3, torque on the bus over [t_k, t_k+1) (one more when stopped)
    wheel_torque_saturated: np.ndarray    # (n+1) x N, as the wheel state message flags them
    wheel_momentum_saturated: np.ndarray  # (n+1) x N
    events: list = field(default_factory=list)   # {"step", "t_s", "severity", "source", "code", "text"}
    stopped: str = ""                     # why the plant stopped the run early ("" if it did not)
    thruster_on_s: np.ndarray | None = None    # n x thrusters, the pulses fired (a plant with thrusters)
    propellant_kg: float = 0.0            # what they used


def simulate(model: PlantModel, dt: float, n_steps: int, controller: Controller | None = None,
             disturbance: TorqueProfile | None = None, faults=None, gate=None, step_check=None) -> Trajectory:
    """Run ``n_steps`` control periods of ``dt`` [s] and return the sampled trajectory.

    ``faults``: a :class:`marsis_sim.sil.faults.FaultInjector`; ``gate``: the plant's
    :class:`marsis_sim.command_gate.CommandGate` (as the plant node applies it); both with
    ``emit`` left to this loop, which collects their events. ``step_check(k)`` is called before
    each step (a campaign's per-case timeout raises from it). (:func:`simulate_batch`, for a
    batch of one.)"""
    def ctrl(bo):
        u = controller(bo.case(0))
        if _commands_thrusters(u):               # (motor torques, thruster on-times)
            return np.asarray(u[0], dtype=float)[None], np.asarray(u[1], dtype=float)[None]
        return np.asarray(u, dtype=float)[None]
    ctrl.case_events = lambda b: getattr(controller, "events", [])
    return simulate_batch([model], dt, n_steps, None if controller is None else ctrl, [disturbance], [faults],
                          [gate], step_check)[0]


def add_controller_events(tr: Trajectory, events, source: str = "adcs") -> None:
    """The controller's events (``step``, ``severity``, ``code``, ``text``: as
    marsis_adcs.software.Event) among the trajectory's, as the flight software's node publishes
    them on the events topic: at the time of the step it answered, in step order."""
    add = [{"step": int(e.step), "t_s": float(round(tr.t_s[e.step] - tr.t_s[0], 9)),
            "severity": str(e.severity).lower(), "source": source, "code": e.code, "text": e.text}
           for e in events if e.step < len(tr.t_s)]
    if add:
        tr.events[:] = sorted(tr.events + add, key=lambda d: d["step"])


def _commands_thrusters(u) -> bool:
    """A controller's answer is ``(motor torques, thruster on-times)``, not torques alone."""
    return isinstance(u, tuple) and len(u) == 2 and np.ndim(u[0]) >= 1 and np.ndim(u[1]) >= 1


def simulate_batch(models: list, dt: float, n_steps: int, controller=None, disturbances=None, faults=None,
                   gates=None, step_check=None) -> list[Trajectory]:
    """:func:`simulate` for B cases at once: ``models`` (their plants), ``controller(outputs) ->
    motor torques (B, N)`` (or ``(torques, thruster on-times (B, thrusters))`` for plants with
    thrusters: their pulses' mean torque joins the disturbance on the bus) on
    :class:`~.batch.BatchOutputs` (the sensed attitude where a case's faults make one), and per
    case a disturbance profile, a fault injector and a command gate (lists, None entries for
    none). Each case's trajectory is the one it has alone."""
    from .physics.batch import PlantBatch
    from .sil.faults import PlanBatch
    B = len(models)
    disturbances = disturbances or [None] * B
    faults = faults or [None] * B
    gates = gates or [None] * B
    plant = PlantBatch(models)
    plant.prepare(dt)
    events: list[list] = [[] for _ in range(B)]
    t0 = [stamp_parts(m.t) for m in models]

    def emit(b, source):
        def f(k, severity, code, text):
            sec, ns = stamp_parts(float(plant.t[b]))
            events[b].append({"step": int(k), "t_s": ((sec - t0[b][0]) * 1_000_000_000 + ns - t0[b][1]) / 1e9,
                              "severity": ("info", "warn", "error")[min(int(severity), 2)], "source": source,
                              "code": code, "text": text})
        return f
    for b in range(B):
        if faults[b] is not None:
            faults[b].emit = emit(b, "faults")
        if gates[b] is not None:
            gates[b].emit = emit(b, "plant")     # (before they are stacked: the stack keeps them)
    sensing = [b for b in range(B) if faults[b] is not None and faults[b].plan.sensor_active]
    commanding = [b for b in range(B) if faults[b] is not None]
    faulty_commands = [b for b in commanding if not faults[b].plan.passes_commands]
    has_gate = np.array([g is not None for g in gates])
    gate = None
    if has_gate.any():
        from .command_gate import CommandGate, CommandGates
        template = next(g for g in gates if g is not None)
        gate = CommandGates.stack([g if g is not None else CommandGate(template.n_wheels, "", 0.0, 0.0, 1, "zero")
                                   for g in gates])
    told = [False] * B
    stopped, n_dist = [""] * B, [n_steps] * B
    live = np.ones(B, dtype=bool)
    zero = np.zeros((B, models[0].n_wheels))
    rec = [plant.outputs()]
    wheels_route = np.array([p is not None and p.route == "wheels" for p in disturbances])
    dist = _disturbances(ProfileBatch(disturbances), plant.t, dt, n_steps) \
        if any(p is not None for p in disturbances) else np.zeros((n_steps, B, 3))
    # each step's torques through the wheels and on the bus (None: no case has any)
    DWs = np.where(wheels_route[None, :, None], dist, 0.0) if wheels_route.any() else None
    DEs = np.where(wheels_route[None, :, None], 0.0, dist) if (~wheels_route).any() else None
    plans = PlanBatch([faults[b].plan for b in sensing]) if sensing else None
    steps_done = [n_steps] * B
    failures = plant.failures
    thrusting = [b for b in range(B) if getattr(models[b], "thrusters", None) is not None]
    fired: dict = {b: [] for b in thrusting}
    used = {b: 0.0 for b in thrusting}
    for k in range(n_steps):
        if step_check is not None:
            step_check(k)
        U = zero
        out = rec[-1]
        if k == 0:                        # (the fault node tells its command delay at step 0)
            for b in commanding:
                faults[b].tell(k)
        T_on = None
        if controller is not None:
            U = controller(_sensed(out, k, plans, sensing) if sensing else out)
            if _commands_thrusters(U):                 # (motor torques, thruster on-times)
                U, T_on = U
                T_on = np.asarray(T_on, dtype=float)
                for b in range(B):
                    if b not in thrusting and T_on[b].any():
                        raise ValueError(f"case {b}: thruster on-times commanded, and the plant has no thrusters "
                                         f"(thrusters.yaml is not among its parameters)")
            U = np.array(U, dtype=float)
            if faulty_commands:
                present = np.ones(B, dtype=bool)
                for b in faulty_commands:                  # delays, drops, corruptions
                    if live[b]:
                        cmd = faults[b].command(k, U[b].tolist())
                        present[b] = cmd is not None
                        if cmd is not None:
                            U[b] = cmd
            if gate is not None:
                U, halted = gate.torques(k, U, present if faulty_commands else np.ones(B, dtype=bool),
                                         cases=np.nonzero(live & has_gate)[0])
                for b, why in halted.items():
                    stopped[b] = f"rejected input, stopping the run: {why}"
                    live[b], steps_done[b], n_dist[b] = False, k, k + 1
            if faulty_commands:
                U[~present & ~has_gate] = 0.0
        for b, wf in failures:
            if live[b] and not told[b] and wf.active(float(plant.t[b])):
                told[b] = True
                emit(b, "plant")(k, WARN, "wheel_failure", f"wheel {wf.name} failed ({wf.kind}) at t = {wf.from_s:g} s")
        if gate is not None and not live.any():
            break
        DE = None if DEs is None else DEs[k]
        if thrusting:
            tau = np.zeros((B, 3))
            for b in thrusting:
                thr = models[b].thrusters
                p, tau[b] = thr.fire(np.zeros(thr.n) if T_on is None else T_on[b], dt)
                fired[b].append(p)
                used[b] += thr.propellant_kg(p)      # step by step, as the plant node sums it
            DE = tau if DE is None else DE + tau
        plant.step(dt, U, None if DWs is None else DWs[k], DE)
        rec.append(plant.outputs())
    plant.sync()
    cols = _columns(rec)
    out = [Trajectory(*(col[:steps_done[b] + 1, b] for col in cols[:7]),
                      dist[:n_dist[b] if disturbances[b] is not None else steps_done[b], b],
                      *(col[:steps_done[b] + 1, b] for col in cols[7:]), events[b], stopped[b])
           for b in range(B)]
    events_of = getattr(controller, "case_events", None)
    for b in range(B) if events_of is not None else ():
        add_controller_events(out[b], events_of(b))
    for b in thrusting:
        on = np.array(fired[b][:steps_done[b]]).reshape(-1, models[b].thrusters.n)
        out[b].thruster_on_s, out[b].propellant_kg = on, used[b]
    return out


def _disturbances(profiles: ProfileBatch, t0: np.ndarray, dt: float, n_steps: int) -> np.ndarray:
    """(n_steps, B, 3): each step's disturbance, sampled as the node answers the state of step k
    (at ``t_k`` in whole nanoseconds plus ``dt / 2``; ``t_k`` accumulated as the plant does)."""
    ts = np.empty((n_steps, t0.size))
    t = t0
    for k in range(n_steps):
        ts[k] = t
        t = t + dt
    flat = ts.ravel().tolist()
    times = {x: sample_time_s(*stamp_parts(x), dt) for x in set(flat)}
    return profiles.torques(np.array([times[x] for x in flat]).reshape(ts.shape))


def _columns(rec: list) -> tuple:
    """The recorded steps as (steps, B, ...) arrays, in :class:`Trajectory`'s order; the Euler
    angles and the boom tips computed once for all steps (the same element by element as at
    each step)."""
    from .physics.batch import euler_zxy, row_columns, tip_deflection
    st = lambda name: np.stack([getattr(o, name) for o in rec])     # noqa: E731
    if "_Y" in rec[0].__dict__:                   # the compiled step's outputs: its rows, all there
        X, Y, F = st("_X"), st("_Y"), st("_F")
        c = row_columns(F.shape[3], Y.shape[2])
        S, B = X.shape[0], X.shape[1]
        d = rec[0].__dict__
        return (st("t_s"), Y[:, :, c["euler"]], X[:, :, 4:7], Y[:, :, c["speed"]], Y[:, :, c["momentum"]],
                Y[:, :, c["tips"]].reshape(S, B, -1, 3), X[:, :, d["_eta"]], F[:, :, 0], F[:, :, 1])
    eta = st("modal_coordinates")
    tips = rec[0]._tips
    q = st("q_lvlh_to_body")
    S, B = q.shape[0], q.shape[1]
    euler = euler_zxy(q.reshape(S * B, 4)).reshape(S, B, 3)
    if tips is None:
        tip = np.zeros((S, B, 0, 3))
    elif all(T is tips[0] for T in tips):          # one vehicle: all cases at once
        tip = tip_deflection(tips[0], eta).reshape(S, B, -1, 3)
    else:
        tip = np.stack([tip_deflection(T, eta[:, b]) for b, T in enumerate(tips)], axis=1).reshape(S, B, -1, 3)
    return (st("t_s"), euler, st("omega_body_mci_rad_s"), st("wheel_speed_rad_s"), st("wheel_momentum_nms"), tip,
            eta, st("wheel_torque_saturated"), st("wheel_momentum_saturated"))


def _sensed(out, k: int, plans, sensing: list[int]):
    """The outputs the controllers see: the truth, with the sensed attitude of the cases whose
    faults make one (:func:`marsis_sim.sil.faults.sense_attitude`'s arithmetic)."""
    if not sensing:
        return out
    from .sil.faults import sensed_batch
    from .physics.batch import quat_product
    idx = np.array(sensing)
    q = out.q_lvlh_to_body[idx]
    qs, dw = sensed_batch(plans, k, q)
    q_ml = quat_product(out.q_mci_to_body[idx], np.column_stack([-q[:, 0], -q[:, 1], -q[:, 2], q[:, 3]]))
    changed = {"q_lvlh_to_body": (qs,), "q_mci_to_body": (quat_product(q_ml, qs),),
               "omega_body_mci_rad_s": (out.omega_body_mci_rad_s[idx] + dw,),
               "omega_body_lvlh_rad_s": (out.omega_body_lvlh_rad_s[idx] + dw,)}
    arrays = {}
    for name, (v,) in changed.items():
        a = np.array(getattr(out, name))
        a[idx] = v
        arrays[name] = a
    if len(sensing) < len(out.t_s):          # the truth's Euler angles where no sensor fault
        e = np.array(out.euler_rad)
        from .physics.batch import euler_zxy
        e[idx] = euler_zxy(qs)
        arrays["euler_rad"] = e
    return out.replace(**arrays)
