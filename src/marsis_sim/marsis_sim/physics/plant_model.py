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

from typing import Mapping

import numpy as np

from ..params import ParameterError, require, require_vector
from .frames import dcm, from_euler_zxy, qmul
from .orbit import KeplerOrbit, OrbitParams, gravity_gradient_torque_q
from .solar import SolarPressure
from .outputs import PlantOutputs, WheelLimitReport  # noqa: F401  (the plant's output types, defined below it)
from .spacecraft import RigidSpacecraft, SpacecraftParams
from .wheel_failure import WheelFailure

MODELS = ("flexible", "rigid")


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
        cache.remember(k, sc)               # plants of these parameters in this process share it
    sc.cache_key = k
    return sc, sc.vehicle.inertia_kgm2, sc.vehicle.params.wheels


class PlantModel:
    """The spacecraft in a Keplerian Mars orbit with gravity-gradient torque."""

    def __init__(self, params: Mapping):
        self.sc, self.inertia_kgm2, self.wheels = build_dynamics(params)
        self._J_rows = self.inertia_kgm2.tolist()
        self.flexible = not isinstance(self.sc, RigidSpacecraft)
        op = OrbitParams.from_dict(params)
        self.orbit = KeplerOrbit(op)
        self.orbit_key = repr(op)              # plants of one orbit share its samples (physics.batch)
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
        self.thrusters = None                   # the reaction control thrusters, where the plant has them
        if "thrusters" in params:
            from .thrusters import ThrusterParams, ThrusterSet
            com = self.sc.vehicle.com_bus_m if self.flexible else np.zeros(3)
            self.thrusters = ThrusterSet(ThrusterParams.from_dict(params), com_bus_m=com)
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
        the bus directly. (The arithmetic is :func:`.batch.advance`'s, for a batch of one.)
        """
        from .batch import advance
        dw = None if disturbance_wheels_body_nm is None else np.asarray(disturbance_wheels_body_nm, float)[None]
        de = None if disturbance_external_body_nm is None else \
            np.asarray(disturbance_external_body_nm, dtype=float).reshape(1, 3)
        advance([self], dt, np.asarray(motor_torque_nm, dtype=float).reshape(1, -1), dw, de)

    def integrate(self, dt: float, applied_nm: np.ndarray, tau_dist: tuple) -> np.ndarray:
        """The state after ``dt`` with the wheels' applied torques and the held external
        disturbance (``plant.substeps`` steps of the integrator)."""
        self._tau_dist = tau_dist
        h = dt / self.substeps
        x = self.x
        if self._kernel is not None:            # the same step, compiled (vehicle.kernel)
            # pragma: no mutate start (as in __init__)
            step = self.compiled_step(h)
            tau = np.array(tau_dist)
            for i in range(self.substeps):
                x = step(x, self.t + i * h, applied_nm, tau)
            return x
            # pragma: no mutate end
        for i in range(self.substeps):
            x = self.sc.step(x, self.t + i * h, h, applied_nm, self.external_torque)
        return x

    def compiled_step(self, h: float):
        """The compiled step of length ``h`` (made once)."""
        step = self._compiled.get(h)            # pragma: no mutate
        if step is None:                        # pragma: no mutate
            step = self._compiled[h] = self._kernel.CompiledStep(self.sc, h, self._orb_c)   # pragma: no mutate
        return step

    def outputs(self) -> PlantOutputs:
        """What the plant publishes now (:func:`.batch.outputs`, for a batch of one)."""
        from .batch import outputs
        lim = self.last_limits
        return outputs([self], self.x[None], lim.applied_nm[None], lim.torque_saturated[None],
                       lim.momentum_saturated[None]).case(0)
