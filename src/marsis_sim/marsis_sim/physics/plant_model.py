"""The simulated spacecraft as one object: orbit + rigid bus + wheels + gravity gradient.

This is the truth model behind the plant node, free of ROS. ``PlantModel.step`` advances by
one lock-step period with the inputs held; ``PlantModel.outputs`` gives what the node
publishes. A flexible spacecraft (a later model) offers the same two methods and fills
``boom_*`` in its outputs; nothing in the node or the topics changes.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

from .frames import dcm, euler_zxy, from_euler_zxy, qconj, qmul
from .orbit import KeplerOrbit, OrbitParams, OrbitSample, gravity_gradient_torque
from ..params import ParameterError, require, require_vector
from .spacecraft import RigidSpacecraft, SpacecraftParams, WheelLimitReport


@dataclass
class PlantOutputs:
    """Everything the plant publishes for one step (SI units, frames in the names)."""

    t_s: float
    orbit: OrbitSample
    q_mci_to_body: np.ndarray
    q_lvlh_to_body: np.ndarray
    omega_body_mci_rad_s: np.ndarray
    omega_body_lvlh_rad_s: np.ndarray
    euler_rad: tuple[float, float, float]          # (roll, pitch, yaw), Z-X-Y sequence
    wheel_speed_rad_s: np.ndarray
    wheel_momentum_nms: np.ndarray                 # relative spin momentum
    wheel_applied_torque_nm: np.ndarray
    wheel_torque_saturated: np.ndarray
    wheel_momentum_saturated: np.ndarray
    wheel_momentum_body_nms: np.ndarray
    boom_names: tuple[str, ...] = ()
    boom_tip_deflection_body_m: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    modal_coordinates: np.ndarray = field(default_factory=lambda: np.zeros(0))
    modal_rates: np.ndarray = field(default_factory=lambda: np.zeros(0))


class PlantModel:
    """Rigid spacecraft in a Keplerian Mars orbit with gravity-gradient torque."""

    def __init__(self, params: Mapping):
        self.sc_params = SpacecraftParams.from_dict(params)
        self.orbit = KeplerOrbit(OrbitParams.from_dict(params))
        self.sc = RigidSpacecraft(self.sc_params)
        self.mu = self.orbit.p.mu_m3_s2
        self.gravity_gradient = require(params, "plant.gravity_gradient", kind=bool, default=True)
        self.t0 = require(params, "plant.t_start_s", -1e7, 1e7, default=0.0)
        self.A_pinv = np.linalg.pinv(self.sc_params.wheels.axes_body)
        euler0 = np.deg2rad(require_vector(params, "plant.initial.euler_lvlh_to_body_deg", 3,
                                           -180.0, 180.0, default=[0.0, 0.0, 0.0]))
        rate0 = require_vector(params, "plant.initial.omega_body_lvlh_rad_s", 3, -1.0, 1.0,
                               default=[0.0, 0.0, 0.0])
        spd0 = require_vector(params, "plant.initial.wheel_speed_rad_s", None, -1e4, 1e4,
                              default=np.zeros(self.sc.n_wheels))
        if spd0.size != self.sc.n_wheels:
            raise ParameterError(f"parameter 'plant.initial.wheel_speed_rad_s' must have "
                                 f"{self.sc.n_wheels} values, got {spd0.size}")
        orb = self.orbit.sample(self.t0)
        q_lb = from_euler_zxy(euler0[0], euler0[1], euler0[2])     # (roll, pitch, yaw)
        q_mb = qmul(orb.q_mci_to_lvlh, q_lb)
        w_lvlh_b = dcm(q_lb).T @ np.array([0.0, 0.0, orb.lvlh_rate_rad_s])
        self.t = self.t0
        self.x = self.sc.initial_state(q_mb, w_lvlh_b + rate0, spd0)
        n = self.sc.n_wheels
        self.last_limits = WheelLimitReport(np.zeros(n), np.zeros(n, bool), np.zeros(n, bool))

    @property
    def n_wheels(self) -> int:
        return self.sc.n_wheels

    @property
    def wheel_names(self) -> tuple[str, ...]:
        return self.sc_params.wheels.names

    def external_torque(self, t: float, x: np.ndarray) -> np.ndarray:
        if not self.gravity_gradient:
            return np.zeros(3)
        orb = self.orbit.sample(t)
        r_body = dcm(x[0:4]).T @ orb.r_mci_m
        return gravity_gradient_torque(self.mu, r_body, self.sc_params.inertia_kgm2)

    def step(self, dt: float, motor_torque_nm: np.ndarray, disturbance_wheels_body_nm=None,
             disturbance_external_body_nm=None) -> None:
        """Advance by ``dt`` [s] with the inputs held (zero-order hold).

        ``motor_torque_nm``: the flight software's wheel motor torques. A disturbance torque
        routed through the wheels (torque on the bus, body axes) is turned into motor torques
        with the wheels' pseudo-inverse and added before the limits; an external one acts on
        the bus directly.
        """
        u = np.asarray(motor_torque_nm, dtype=float).copy()
        if disturbance_wheels_body_nm is not None:
            u += -self.A_pinv @ np.asarray(disturbance_wheels_body_nm, dtype=float)
        self.last_limits = self.sc.apply_wheel_limits(self.x, u, dt)
        tau_dist = np.zeros(3) if disturbance_external_body_nm is None else \
            np.asarray(disturbance_external_body_nm, dtype=float)
        ext = (lambda t, x: self.external_torque(t, x) + tau_dist)
        self.x = self.sc.rk4_step(self.x, self.t, dt, self.last_limits.applied_nm, ext)
        self.t += dt

    def outputs(self) -> PlantOutputs:
        orb = self.orbit.sample(self.t)
        q_mb, om, _ = self.sc.split(self.x)
        q_lb = qmul(qconj(orb.q_mci_to_lvlh), q_mb)
        if q_lb[3] < 0:
            q_lb = -q_lb
        w_lvlh_b = dcm(q_lb).T @ np.array([0.0, 0.0, orb.lvlh_rate_rad_s])
        h_rel = self.sc.wheel_momentum_rel_nms(self.x)
        lim = self.last_limits
        return PlantOutputs(
            t_s=self.t, orbit=orb, q_mci_to_body=q_mb.copy(), q_lvlh_to_body=q_lb,
            omega_body_mci_rad_s=om.copy(), omega_body_lvlh_rad_s=om - w_lvlh_b,
            euler_rad=euler_zxy(q_lb), wheel_speed_rad_s=self.sc.wheel_speed_rad_s(self.x),
            wheel_momentum_nms=h_rel, wheel_applied_torque_nm=lim.applied_nm.copy(),
            wheel_torque_saturated=lim.torque_saturated.copy(),
            wheel_momentum_saturated=lim.momentum_saturated.copy(),
            wheel_momentum_body_nms=self.sc_params.wheels.axes_body @ h_rel)
