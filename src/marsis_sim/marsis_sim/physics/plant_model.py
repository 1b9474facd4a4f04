"""The simulated spacecraft as one object: orbit + vehicle + wheels + gravity gradient.

This is the truth model behind the plant node, free of ROS. ``PlantModel.step`` advances by
one control period with the inputs held; ``PlantModel.outputs`` gives what the node
publishes. ``plant.model`` chooses the vehicle:

* ``flexible`` (default): the bus, wheels and three booms of :mod:`.vehicle` (parameters
  ``vehicle.*`` from ``vehicle.yaml`` and ``booms.*`` from ``booms_calibrated.yaml``);
* ``rigid``: the rigid bus with wheels of :mod:`.spacecraft` (``spacecraft.inertia_kgm2``).

``plant.substeps`` integration steps are taken per control period (the flexible model's
linear part is exact for any step; see the README's step-size convergence table).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

from ..params import ParameterError, require, require_vector
from .frames import dcm, euler_zxy, from_euler_zxy, qmul
from .orbit import KeplerOrbit, OrbitParams, OrbitSample, gravity_gradient_torque_q
from .solar import SolarPressure
from .spacecraft import RigidSpacecraft, SpacecraftParams, WheelLimitReport
from .wheel_failure import WheelFailure

MODELS = ("flexible", "rigid")


@dataclass
class PlantOutputs:
    """Everything the plant publishes for one step (SI units, frames in the names). The arrays
    may be read-only views of the plant's state: copy before changing them."""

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


def build_dynamics(params: Mapping):
    """The vehicle's equations of motion chosen by ``plant.model``."""
    model = require(params, "plant.model", kind=str, default="flexible")
    if model not in MODELS:
        raise ParameterError(f"parameter 'plant.model' = {model!r}: allowed {MODELS}")
    if model == "rigid":
        sc = RigidSpacecraft(SpacecraftParams.from_dict(params))
        return sc, sc.params.inertia_kgm2, sc.params.wheels
    from .vehicle import cache
    from .vehicle.dynamics import FlexibleSpacecraft
    from .vehicle.model import Vehicle, VehicleParams
    vp = VehicleParams.from_dict(params)
    k = cache.key(vp)
    sc = cache.load(k)
    if not isinstance(sc, FlexibleSpacecraft):
        sc = FlexibleSpacecraft(Vehicle(vp))
    sc.cache_key = k
    return sc, sc.vehicle.inertia_kgm2, sc.vehicle.params.wheels


class PlantModel:
    """The spacecraft in a Keplerian Mars orbit with gravity-gradient torque."""

    def __init__(self, params: Mapping):
        self.sc, self.inertia_kgm2, self.wheels = build_dynamics(params)
        self._J_rows = self.inertia_kgm2.tolist()
        self.flexible = not isinstance(self.sc, RigidSpacecraft)
        self.orbit = KeplerOrbit(OrbitParams.from_dict(params))
        self.mu = self.orbit.p.mu_m3_s2
        self.gravity_gradient = require(params, "plant.gravity_gradient", kind=bool, default=True)
        self.solar = SolarPressure.from_dict(params)
        self.substeps = require(params, "plant.substeps", 1, 10000, kind=int, default=1)
        self.t0 = require(params, "plant.t_start_s", -1e7, 1e7, default=0.0)
        self.A_pinv = np.linalg.pinv(self.wheels.axes_body)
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
        self.x.flags.writeable = False          # outputs() hands out views of it, as after a step
        n = self.sc.n_wheels
        self.last_limits = WheelLimitReport(np.zeros(n), np.zeros(n, bool), np.zeros(n, bool))
        self._tau_dist = (0.0, 0.0, 0.0)
        self._no_booms = ((), np.zeros((0, 3)), np.zeros(0), np.zeros(0))
        self.wheel_failure = WheelFailure.from_dict(params, self.wheels.names)
        # The compiled step (vehicle.kernel), where it computes this plant's external torque.
        # pragma: no mutate start (tests/test_kernel.py holds this path against the Python
        # reference; `make mutate` imports src/, which has no compiled module, so its tests
        # never reach these lines)
        self._compiled: dict = {}
        self._kernel = None
        if self.flexible and self.solar is None:
            from .vehicle import kernel
            if kernel.available():
                self._kernel = kernel
                self._orb_c = kernel.orbit_constants(self.orbit, self._J_rows, self.gravity_gradient)
        # pragma: no mutate end

    @property
    def integrator(self) -> str:
        """The integration method: ``etdrk4-c`` (the compiled step of :mod:`.vehicle.kernel`),
        ``etdrk4-python`` (its reference) or ``rk4`` (the rigid bus)."""
        # pragma: no mutate start (as above)
        if not self.flexible:
            return "rk4"
        return "etdrk4-c" if self._kernel is not None else "etdrk4-python"
        # pragma: no mutate end

    @property
    def n_wheels(self) -> int:
        return self.sc.n_wheels

    def prepare(self, dt: float) -> None:
        """Precompute what stepping by ``dt`` needs (the flexible model's matrix exponentials,
        ~0.3 s), so that the first step costs no more than the others."""
        if self.flexible:
            h = dt / self.substeps
            if h not in self.sc._steps:          # new to this (possibly cached) model: keep it
                self.sc.etd(h)
                from .vehicle import cache
                cache.save(self.sc.cache_key, self.sc)

    @property
    def wheel_names(self) -> tuple[str, ...]:
        return self.wheels.names

    def external_torque(self, t: float, q_mci_to_body) -> tuple[float, float, float]:
        """Gravity gradient and solar pressure (each if enabled) plus the external disturbance
        held over the step [N m, body axes], as three floats (evaluated at every stage)."""
        tx, ty, tz = self._tau_dist
        if self.gravity_gradient:
            gx, gy, gz = gravity_gradient_torque_q(self.mu, self.orbit.position_mci(t), q_mci_to_body,
                                                   self._J_rows)
            tx, ty, tz = tx + gx, ty + gy, tz + gz
        if self.solar is not None:
            s = self.solar.torque_body_nm(np.asarray(q_mci_to_body, dtype=float))
            tx, ty, tz = tx + float(s[0]), ty + float(s[1]), tz + float(s[2])
        return tx, ty, tz

    def step(self, dt: float, motor_torque_nm: np.ndarray, disturbance_wheels_body_nm=None,
             disturbance_external_body_nm=None) -> None:
        """Advance by ``dt`` [s] with the inputs held (zero-order hold).

        ``motor_torque_nm``: the flight software's wheel motor torques. A disturbance torque
        routed through the wheels (torque on the bus, body axes) is turned into motor torques
        with the wheels' pseudo-inverse and added before the limits; an external one acts on
        the bus directly.
        """
        u = np.array(motor_torque_nm, dtype=float)
        if disturbance_wheels_body_nm is not None:
            u -= self.A_pinv @ np.asarray(disturbance_wheels_body_nm, dtype=float)
        self.last_limits = self.sc.apply_wheel_limits(self.x, u, dt)
        if self.wheel_failure is not None and self.wheel_failure.active(self.t):
            lim = self.last_limits
            h_rel = self.wheels.spin_inertia_kgm2 * self.sc.wheel_speed_rad_s(self.x)
            applied = self.wheel_failure.torques(lim.applied_nm, h_rel, dt)
            applied.flags.writeable = False
            self.last_limits = WheelLimitReport(applied, lim.torque_saturated, lim.momentum_saturated)
        self._tau_dist = (0.0, 0.0, 0.0) if disturbance_external_body_nm is None else \
            tuple(np.asarray(disturbance_external_body_nm, dtype=float).reshape(3).tolist())
        h = dt / self.substeps
        if self._kernel is not None:            # the same step, compiled (vehicle.kernel)
            # pragma: no mutate start (as in __init__)
            step = self._compiled.get(h)
            if step is None:
                step = self._compiled[h] = self._kernel.CompiledStep(self.sc, h, self._orb_c)
            u, tau = self.last_limits.applied_nm, np.array(self._tau_dist)
            for i in range(self.substeps):
                self.x = step(self.x, self.t + i * h, u, tau)
            # pragma: no mutate end
        else:
            for i in range(self.substeps):
                self.x = self.sc.step(self.x, self.t + i * h, h, self.last_limits.applied_nm,
                                      self.external_torque)
        self.x.flags.writeable = False          # outputs() hands out views of it
        self.t += dt

    def outputs(self) -> PlantOutputs:
        orb = self.orbit.sample(self.t)
        x = self.x
        q_mb, om = x[0:4], x[4:7]
        a, b, c, d = orb.q_mci_to_lvlh.tolist()
        e, f, g, h = q_mb.tolist()          # q_lb = conj(q_ml) * q_mb, scalar part kept >= 0
        qx, qy, qz, qw = d * e - a * h - b * g + c * f, d * f - b * h - c * e + a * g, \
            d * g - c * h - a * f + b * e, d * h + a * e + b * f + c * g
        if qw < 0:
            qx, qy, qz, qw = -qx, -qy, -qz, -qw
        # third row of dcm(q_lb): LVLH z in body axes
        r20, r21, r22 = 2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)
        n = orb.lvlh_rate_rad_s
        speed = self.sc.wheel_speed_rad_s(x)
        h_rel = self.wheels.spin_inertia_kgm2 * speed
        lim = self.last_limits
        if self.flexible:
            sc = self.sc
            eta = x[sc.eta_slice]
            flex = (sc.vehicle.boom_names, sc.vehicle.tip_deflection_body_m(eta), eta, x[sc.eta_dot_slice])
        else:
            flex = self._no_booms
        # views of the state and the limit report: both are replaced, never changed in place
        return PlantOutputs(
            self.t, orb, q_mb, np.array((qx, qy, qz, qw)), om,
            om - np.array((n * r20, n * r21, n * r22)), euler_zxy((qx, qy, qz, qw)), speed, h_rel,
            lim.applied_nm, lim.torque_saturated, lim.momentum_saturated, self.wheels.axes_body @ h_rel,
            *flex)
