"""The flight software as an in-process controller, for the simulator's in-process loop and
campaigns (``campaign.controller: marsis_adcs.inprocess:controller``): the same law and
allocation the ADCS node runs, from the same parameters, so that a case run in process and
the same case run through ROS give the same commands, bit for bit. The simulator never
imports this package: a campaign names this factory, and loads it.
"""
from __future__ import annotations

from typing import Mapping

import numpy as np

from .allocation import AllocationBatch, WheelConfig, allocate
from .control_law import LawBatch, NadirHoldLaw
from .navigation import AttitudeDetermination, NavigationParams

AXES = ("roll", "yaw", "pitch")


def controller(parameters: Mapping, step_s: float):
    """``step(outputs) -> motor torques [N m]`` of the ADCS with the node's ``parameters``
    (its params files and overrides, as a nested mapping) at the control period ``step_s``.
    ``outputs``: the plant's outputs of a step (attitude, rates, orbit, wheel momenta). An
    input the law refuses (not finite) gets zero torque, as the node's FAULT mode does.
    ``step.applied`` holds the parameters as the law applies them (gains, inertia)."""
    law = NadirHoldLaw.from_dict(parameters)
    wheels = WheelConfig.from_dict(parameters)
    zero = np.zeros(wheels.axes_body.shape[1])

    def step(out) -> np.ndarray:
        try:
            o, h = _law_on_truth(law, out, zero.size)
        except ValueError:
            return zero
        return allocate(wheels, o.torque_body_nm, h, step_s).motor_torque_nm

    step.applied = applied(law)
    return step


def _law_on_truth(law: NadirHoldLaw, out, n_wheels: int):
    """The law's output on a step's plant outputs and the wheels' momenta; ValueError for an
    input it refuses (the node's FAULT)."""
    o = law.compute(out.q_lvlh_to_body, out.omega_body_mci_rad_s, out.orbit.lvlh_rate_rad_s,
                    out.orbit.lvlh_accel_rad_s2)
    h = np.asarray(out.wheel_momentum_nms, dtype=float)
    if h.size != n_wheels:
        raise ValueError(f"{h.size} wheel momenta, the ADCS is configured for {n_wheels}")
    return o, h


def unloading_controller(parameters: Mapping, step_s: float):
    """:func:`controller` with wheel off-loading by the thrusters (``thrusters`` of
    thrusters.yaml and an ``unloading`` section in ``parameters``; ``unloading.com_bus_m``
    the centre of mass the software assumes): ``step(outputs) -> (motor torques, thruster
    on-times)``. The thrusters' torque is fed forward to the wheels, which hold the attitude
    and so take the momentum as it is removed. ``step.unloading`` is the off-loading's state."""
    from .thrusters import Unloader
    law = NadirHoldLaw.from_dict(parameters)
    wheels = WheelConfig.from_dict(parameters)
    off = Unloader(parameters)
    zero_u, zero_t = np.zeros(wheels.axes_body.shape[1]), np.zeros(len(off.cfg.names))

    def step(out):
        try:
            o, h = _law_on_truth(law, out, zero_u.size)
        except ValueError:
            return zero_u, zero_t
        t, thrust = off.step(wheels.axes_body @ h, step_s)
        return allocate(wheels, o.torque_body_nm - thrust, h, step_s).motor_torque_nm, t

    step.unloading = off
    step.applied = applied(law)
    return step


def flown_controller(parameters: Mapping, step_s: float):
    """The ADCS node's flown path as an in-process controller: ``step(inputs) -> motor
    torques``, ``inputs`` one step's sensor readings, navigation solution and wheel momenta
    (the fields of the simulator's ``FlightInputs``: what the node's messages carry). The
    estimate of the step is ``step.estimate``; nothing is commanded before the first star
    tracker solution, as the node's STANDBY."""
    law = NadirHoldLaw.from_dict(parameters)
    wheels = WheelConfig.from_dict(parameters)
    nav = AttitudeDetermination(NavigationParams.from_dict(parameters))
    zero = np.zeros(wheels.axes_body.shape[1])

    def step(inputs) -> np.ndarray:
        e = step.estimate = nav.step(inputs.gyro, inputs.trackers, inputs.q_mci_to_lvlh)
        h = np.asarray(inputs.wheel_momentum_nms, dtype=float)
        if not e.valid or h.size != zero.size:
            return zero
        try:
            o = law.compute(e.q_lvlh_to_body_est, e.omega_body_mci_rad_s_est, inputs.lvlh_rate_rad_s,
                            inputs.lvlh_accel_rad_s2)
        except ValueError:
            return zero
        return allocate(wheels, o.torque_body_nm, h, step_s).motor_torque_nm

    step.estimate = None
    step.applied = applied(law)
    return step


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


controller.batch = batch
controller.flown = flown_controller
