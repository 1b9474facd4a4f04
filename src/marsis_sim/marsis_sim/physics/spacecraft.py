"""Rigid bus with N reaction wheels: nonlinear rotational dynamics (paper eqs. 6-7).

State ``x = [q_mci_to_body (4), omega_body_mci_rad_s (3), h_wheel_nms (N)]`` where
``h_wheel_i = J_s (a_i . omega + Omega_i)`` is the *absolute* axial momentum of wheel i
(``Omega_i`` its spin rate relative to the bus). With ``J_B`` the inertia of bus plus
locked wheels and ``J_eff = J_B - J_s sum(a_i a_i^T)``:

    H_body      = J_eff omega + A h_wheel                    (total angular momentum)
    J_eff omega' = -omega x H_body - A u + tau_ext           (u: motor torques on the wheels)
    h_wheel'    = u
    q'          = 0.5 q * [omega, 0]

A positive motor torque u_i spins wheel i up about +a_i and applies ``-u_i a_i`` to the bus
(the Basilisk sign convention). The motor torque and momentum (speed) limits are physical
limits of the plant; the flight software sees the flags in ``WheelState``.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Mapping

import numpy as np

from .frames import cross3, dcm, qmul, qnormalize
from ..params import ParameterError, require, require_vector
from .outputs import WheelLimitReport


@dataclass(frozen=True)
class WheelParams:
    """Reaction-wheel assembly. ``axes_body`` is 3 x N (column i = spin axis of wheel i)."""

    names: tuple[str, ...]
    axes_body: np.ndarray
    spin_inertia_kgm2: float
    max_momentum_nms: float
    max_torque_nm: float

    @property
    def count(self) -> int:
        return self.axes_body.shape[1]

    @classmethod
    def from_dict(cls, p: Mapping) -> "WheelParams":
        flat = require_vector(p, "wheels.axes_body", lo=-1.0, hi=1.0)
        if flat.size % 3 or flat.size < 9:
            raise ParameterError("parameter 'wheels.axes_body' must hold 3 values per wheel, "
                                 f"for at least 3 wheels; got {flat.size} values")
        axes = flat.reshape(-1, 3).T
        norms = np.linalg.norm(axes, axis=0)
        if np.any(np.abs(norms - 1.0) > 1e-6):
            raise ParameterError(f"parameter 'wheels.axes_body': every axis must be a unit "
                                 f"vector, norms are {norms}")
        if np.linalg.matrix_rank(axes, tol=1e-6) < 3:
            raise ParameterError("parameter 'wheels.axes_body': the axes must span 3-D space")
        names = p.get("wheels", {}).get("names") or [f"rw{i}" for i in range(axes.shape[1])]
        if len(names) != axes.shape[1]:
            raise ParameterError(f"parameter 'wheels.names' must name {axes.shape[1]} wheels")
        return cls(tuple(str(n) for n in names), axes,
                   require(p, "wheels.spin_inertia_kgm2", 1e-6, 100.0),
                   require(p, "wheels.max_momentum_nms", 1e-3, 1e4),
                   require(p, "wheels.max_torque_nm", 1e-4, 100.0))


def require_inertia(p: Mapping, field: str) -> np.ndarray:
    """Read a 3 x 3 inertia [kg m^2] (row-major, 9 values) that a rigid body can have:
    symmetric, positive definite, principal moments satisfying the triangle inequality."""
    J = require_vector(p, field, length=9, lo=-1e6, hi=1e6).reshape(3, 3)
    if not np.allclose(J, J.T, rtol=0, atol=1e-9 * np.abs(J).max()):
        raise ParameterError(f"parameter '{field}' must be symmetric")
    ev = np.linalg.eigvalsh(J)
    if ev.min() <= 0 or ev.sum() - 2 * ev.max() < -1e-9 * ev.max():
        raise ParameterError(f"parameter '{field}' must be positive definite "
                             f"and satisfy the triangle inequality; eigenvalues {ev}")
    return J


@dataclass(frozen=True)
class SpacecraftParams:
    """Bus inertia ``inertia_kgm2`` (3x3, about the centre of mass, wheels included)."""

    inertia_kgm2: np.ndarray
    mass_kg: float
    wheels: WheelParams

    @classmethod
    def from_dict(cls, p: Mapping) -> "SpacecraftParams":
        J = require_inertia(p, "spacecraft.inertia_kgm2")
        return cls(J, require(p, "spacecraft.mass_kg", 1.0, 1e5), WheelParams.from_dict(p))


@dataclass
class RigidSpacecraft:
    """Equations of motion of the rigid bus with wheels; see the module docstring."""

    params: SpacecraftParams
    J_eff: np.ndarray = field(init=False)
    J_eff_inv: np.ndarray = field(init=False)

    def __post_init__(self):
        w = self.params.wheels
        A = w.axes_body
        self.J_eff = self.params.inertia_kgm2 - w.spin_inertia_kgm2 * (A @ A.T)
        self.J_eff_inv = np.linalg.inv(self.J_eff)

    @property
    def n_wheels(self) -> int:
        return self.params.wheels.count

    def initial_state(self, q_mci_to_body, omega_body_mci_rad_s, wheel_speed_rad_s=None) -> np.ndarray:
        """State vector from attitude, body rate and wheel speeds relative to the bus."""
        w = self.params.wheels
        om = np.asarray(omega_body_mci_rad_s, dtype=float)
        rel = np.zeros(w.count) if wheel_speed_rad_s is None else np.asarray(wheel_speed_rad_s, float)
        h = w.spin_inertia_kgm2 * (w.axes_body.T @ om + rel)
        return np.concatenate([qnormalize(q_mci_to_body), om, h])

    def split(self, x: np.ndarray):
        return x[0:4], x[4:7], x[7:]

    def derivatives(self, x: np.ndarray, u_motor_nm: np.ndarray, tau_ext_body_nm: np.ndarray) -> np.ndarray:
        q, om, h = self.split(x)
        A = self.params.wheels.axes_body
        H = self.J_eff @ om + A @ h
        om_dot = self.J_eff_inv @ (-cross3(om, H) - A @ u_motor_nm + tau_ext_body_nm)
        q_dot = 0.5 * qmul(q, np.array([om[0], om[1], om[2], 0.0]))
        return np.concatenate([q_dot, om_dot, u_motor_nm])

    def rk4_step(self, x: np.ndarray, t: float, dt: float, u_motor_nm: np.ndarray,
                 tau_ext: Callable[[float, np.ndarray], np.ndarray]) -> np.ndarray:
        """One RK4 step with the motor torque held; ``tau_ext(t, x)`` is re-evaluated per stage."""
        f = self.derivatives
        k1 = f(x, u_motor_nm, tau_ext(t, x))
        x2 = x + 0.5 * dt * k1
        k2 = f(x2, u_motor_nm, tau_ext(t + 0.5 * dt, x2))
        x3 = x + 0.5 * dt * k2
        k3 = f(x3, u_motor_nm, tau_ext(t + 0.5 * dt, x3))
        x4 = x + dt * k3
        k4 = f(x4, u_motor_nm, tau_ext(t + dt, x4))
        xn = x + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        xn[0:4] /= np.linalg.norm(xn[0:4])
        return xn

    # ---- derived quantities ---------------------------------------------------------------
    def wheel_speed_rad_s(self, x: np.ndarray) -> np.ndarray:
        """Spin rate of each wheel relative to the bus (:func:`.batch.wheel_speed`)."""
        from .batch import wheel_speed
        _, om, h = self.split(x)
        w = self.params.wheels
        return wheel_speed(h[None], om[None], w.axes_body, w.spin_inertia_kgm2)[0]

    def wheel_momentum_rel_nms(self, x: np.ndarray) -> np.ndarray:
        """Spin momentum relative to the bus, ``J_s * Omega_i``; the momentum limit applies to it."""
        return self.params.wheels.spin_inertia_kgm2 * self.wheel_speed_rad_s(x)

    def angular_momentum_body(self, x: np.ndarray) -> np.ndarray:
        _, om, h = self.split(x)
        return self.J_eff @ om + self.params.wheels.axes_body @ h

    def angular_momentum_mci(self, x: np.ndarray) -> np.ndarray:
        """Total angular momentum in MCI axes [N m s] (conserved without external torque)."""
        return dcm(x[0:4]) @ self.angular_momentum_body(x)

    def kinetic_energy(self, x: np.ndarray) -> float:
        """Rotational kinetic energy of bus and wheels [J]."""
        _, om, h = self.split(x)
        Js = self.params.wheels.spin_inertia_kgm2
        return float(0.5 * om @ self.J_eff @ om + 0.5 * np.sum(h**2) / Js)

    def apply_wheel_limits(self, x: np.ndarray, u_request_nm: np.ndarray, dt: float) -> WheelLimitReport:
        return limit_wheel_torque(self.params.wheels, self.wheel_momentum_rel_nms(x), u_request_nm, dt)

    def step(self, x: np.ndarray, t: float, dt: float, u_motor_nm: np.ndarray,
             tau_ext: Callable[[float, np.ndarray], np.ndarray]) -> np.ndarray:
        """One RK4 step; ``tau_ext(t, q_mci_to_body)`` as for the flexible model."""
        return self.rk4_step(x, t, dt, u_motor_nm, lambda ts, xs: tau_ext(ts, xs[0:4]))


def limit_wheel_torque(w: WheelParams, h_rel_nms: np.ndarray, u_request_nm: np.ndarray,
                       dt: float) -> WheelLimitReport:
    """Clip a motor torque request to the torque limit, and to what keeps every wheel's
    relative momentum ``h_rel_nms`` within the momentum limit over the next step ``dt``
    (:func:`.batch.wheel_limits`, for one plant)."""
    from .batch import wheel_limits
    applied, t_sat, m_sat = wheel_limits(np.asarray(h_rel_nms, float)[None], np.asarray(u_request_nm, float)[None],
                                         w.max_torque_nm, w.max_momentum_nms, dt)
    rep = WheelLimitReport(applied[0], t_sat[0], m_sat[0])
    for a in (rep.applied_nm, rep.torque_saturated, rep.momentum_saturated):
        a.flags.writeable = False              # shared by the plant's outputs
    return rep
