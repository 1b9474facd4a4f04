"""The flight software as an in-process controller, for the simulator's in-process loop and
campaigns (``campaign.controller: marsis_adcs.inprocess:controller``): the same law and
allocation the ADCS node runs, from the same parameters, so that a case run in process and
the same case run through ROS give the same commands, bit for bit. The simulator never
imports this package: a campaign names this factory, and loads it.
"""
from __future__ import annotations

from typing import Mapping

import numpy as np

from .allocation import AllocationBatch, WheelConfig
from .control_law import LawBatch, NadirHoldLaw
from .navigation import AttitudeDetermination, NavigationParams, attitude_sigma
from .software import AttitudeSoftware

AXES = ("roll", "yaw", "pitch")


def controller(parameters: Mapping, step_s: float):
    """``step(outputs) -> motor torques [N m]`` of the ADCS with the node's ``parameters``
    (its params files and overrides, as a nested mapping) at the control period ``step_s``:
    the node's step (:class:`.software.AttitudeSoftware`: the wheels' FDIR where the
    parameters hold ``fdir``, the off-loading where they hold ``unloading``) on the plant's
    outputs of a step (attitude, rates, orbit, wheel momenta). With thrusters the answer is
    ``(motor torques, thruster on-times)``. An input the law refuses (not finite) gets zero
    torque, as the node's FAULT mode does. ``step.applied`` holds the parameters as the law
    applies them (gains, inertia); ``step.software`` the software (its FDIR's isolations);
    ``step.events`` what it reported; ``step.unloading`` the off-loading's state (or None);
    ``step.last`` the last step's command with the law's output (:class:`.software.StepCommand`)."""
    sw = AttitudeSoftware(parameters, step_s)

    def step(out):
        k = step.k
        step.k += 1
        try:
            c = sw.step(k, out.q_lvlh_to_body, out.omega_body_mci_rad_s, out.orbit.lvlh_rate_rad_s,
                        out.orbit.lvlh_accel_rad_s2, out.wheel_momentum_nms, out.orbit.q_mci_to_lvlh,
                        r_mci_m=out.orbit.r_mci_m, v_mci_m_s=out.orbit.v_mci_m_s)
        except ValueError:
            return _zero(sw)
        step.events.extend(c.events)
        step.last = c
        return _answer(sw, c)

    return _attach(step, sw)


def _zero(sw: AttitudeSoftware):
    """Zero torque (and no pulse): the node's FAULT and STANDBY answer."""
    u = np.zeros(sw.n_wheels)
    return u if sw.unloader is None else (u, np.zeros(sw.n_thrusters))


def _answer(sw: AttitudeSoftware, c):
    return c.motor_torque_nm if sw.unloader is None else (c.motor_torque_nm, c.thruster_on_time_s)


def _attach(step, sw: AttitudeSoftware):
    step.k, step.events, step.software, step.unloading, step.last = 0, [], sw, sw.unloader, None
    step.applied = applied(sw.law)
    return step


#: the off-loading in process: :func:`controller` answers with the thrusters' on-times
#: whenever its parameters hold ``unloading`` (thrusters.yaml)
unloading_controller = controller


def flown_controller(parameters: Mapping, step_s: float):
    """The ADCS node's flown path as an in-process controller: ``step(inputs) -> motor
    torques``, ``inputs`` one step's sensor readings, navigation solution and wheel momenta
    (the fields of the simulator's ``FlightInputs``: what the node's messages carry). The
    estimate of the step is ``step.estimate``; nothing is commanded before the first star
    tracker solution, as the node's STANDBY. The control step is :func:`controller`'s."""
    sw = AttitudeSoftware(parameters, step_s, sun_sensors=True)
    nav = AttitudeDetermination(NavigationParams.from_dict(parameters))

    def step(inputs):
        k = step.k
        step.k += 1
        e = step.estimate = nav.step(inputs.gyro, inputs.trackers, inputs.q_mci_to_lvlh)
        if not e.valid:                     # no attitude yet: the timeline, and safe mode, still run
            sw.idle()
            c = sw.step_blind(k, nav.raw_rate_body(), inputs.wheel_momentum_nms, inputs.sun)
            if c is None:
                return _zero(sw)
            step.events.extend(c.events)
            step.last = c if c.law is not None else step.last
            return _answer(sw, c)
        try:
            c = sw.step(k, e.q_lvlh_to_body_est, e.omega_body_mci_rad_s_est, inputs.lvlh_rate_rad_s,
                        inputs.lvlh_accel_rad_s2, inputs.wheel_momentum_nms, inputs.q_mci_to_lvlh, inputs.sun,
                        attitude_sigma(e.covariance), inputs.r_mci_m, inputs.v_mci_m_s, inputs.trackers)
        except ValueError:
            return _zero(sw)
        step.events.extend(c.events)
        step.last = c
        return _answer(sw, c)

    step.estimate = None
    return _attach(step, sw)


def applied(law: NadirHoldLaw) -> dict:
    """The parameters as the law applies them, by their parameter path."""
    g = law.gains
    return {**{f"gains.{ax}.kp_nm_per_rad": float(g.kp_nm_per_rad[i]) for i, ax in enumerate(AXES)},
            **{f"gains.{ax}.kd_nms_per_rad": float(g.kd_nms_per_rad[i]) for i, ax in enumerate(AXES)},
            "spacecraft.inertia_kgm2": law.inertia_kgm2.ravel().tolist(), "control.feedforward": law.feedforward}


def batch(parameters: list, step_s: float):
    """The ADCS of B cases (each with its own parameters) at once: ``step(outputs) -> motor
    torques (B, N)`` on a batch of the plant's outputs (arrays with a case axis). Case b's
    torques are those ``controller(parameters[b], step_s)`` gives, bit for bit.
    ``step.applied``: each case's parameters as its law applies them."""
    if any("fdir" in p or "unloading" in p for p in parameters):
        return _singles([controller(p, step_s) for p in parameters])
    laws = [NadirHoldLaw.from_dict(p) for p in parameters]
    wheels = [WheelConfig.from_dict(p) for p in parameters]
    lb = LawBatch(laws)
    ab = AllocationBatch(wheels)
    n = wheels[0].axes_body.shape[1]

    def step(out) -> np.ndarray:
        tau, valid = lb.compute(out.q_lvlh_to_body, out.omega_body_mci_rad_s, out.lvlh_rate_rad_s,
                                out.lvlh_accel_rad_s2)
        h = np.asarray(out.wheel_momentum_nms, dtype=float)
        if h.shape[1] != n:
            return np.zeros((len(laws), n))
        u = ab.allocate(tau, h, step_s)
        u[~valid] = 0.0
        return u

    step.applied = [applied(law) for law in laws]
    return step


def _singles(steps: list):
    """B single controllers as one batch controller (a software with state of its own per
    case: FDIR, off-loading); all with thrusters or none."""
    thr = {s.software.unloader is not None for s in steps}
    if len(thr) > 1:
        raise ValueError("a batch of cases some with thrusters (unloading) and some without: "
                         "run them as two campaigns")

    def step(out):
        res = [s(out.case(b)) for b, s in enumerate(steps)]
        if steps[0].software.unloader is None:
            return np.stack(res)
        return np.stack([r[0] for r in res]), np.stack([r[1] for r in res])

    step.applied = [s.applied for s in steps]
    step.singles = steps
    return step


controller.batch = batch
controller.flown = flown_controller
