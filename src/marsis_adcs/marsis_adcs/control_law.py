"""Proportional-plus-derivative-plus-feedforward attitude law (paper eq. 28).

    tau = Gamma_p (theta lambda) + Gamma_v (omega_cmd - omega_est) + J alpha_cmd

with ``theta lambda`` the eigenaxis error from the estimated to the commanded attitude
(:func:`marsis_adcs.attitude.eigenaxis_error`). For nadir hold the commanded attitude is the
LVLH frame itself, ``omega_cmd`` is the LVLH rate relative to inertial and ``alpha_cmd`` its
derivative, both about LVLH z (orbit normal) and expressed in body axes. Gains per body axis:
roll (X), yaw (Y), pitch (Z), from Table 3 of the paper.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import Mapping

import math

import numpy as np

from .attitude import eigenaxis_error, rotate_to_body
from .config import ConfigError, number, vector

IDENTITY = np.array([0.0, 0.0, 0.0, 1.0])


@dataclass(frozen=True)
class Gains:
    """Diagonal gains in body axes (X roll, Y yaw, Z pitch)."""

    kp_nm_per_rad: np.ndarray
    kd_nms_per_rad: np.ndarray

    @classmethod
    def from_dict(cls, p: Mapping) -> "Gains":
        def axes(kind, lo, hi):
            return np.array([number(p, f"gains.{ax}.{kind}", lo, hi) for ax in ("roll", "yaw", "pitch")])
        return cls(axes("kp_nm_per_rad", 0.0, 1e6), axes("kd_nms_per_rad", 0.0, 1e6))


@dataclass
class ControlOutput:
    torque_body_nm: np.ndarray
    attitude_error_rad: np.ndarray   # theta * lambda, body axes
    attitude_error_angle_rad: float
    rate_error_rad_s: np.ndarray


@dataclass(frozen=True)
class NadirHoldLaw:
    """Eq. 28 for holding the nominal LVLH attitude (body axes = LVLH axes)."""

    gains: Gains
    inertia_kgm2: np.ndarray
    q_lvlh_to_body_cmd: np.ndarray = field(default_factory=IDENTITY.copy)
    feedforward: bool = True

    @classmethod
    def from_dict(cls, p: Mapping) -> "NadirHoldLaw":
        J = vector(p, "spacecraft.inertia_kgm2", 9).reshape(3, 3)
        ff = p.get("control", {}).get("feedforward", True)
        if not isinstance(ff, bool):
            raise ConfigError(f"parameter 'control.feedforward' must be true or false, got {ff!r}")
        return cls(Gains.from_dict(p), J, IDENTITY.copy(), ff)

    def compute(self, q_lvlh_to_body_est, omega_body_mci_est_rad_s, lvlh_rate_rad_s: float,
                lvlh_accel_rad_s2: float) -> ControlOutput:
        """Torque request on the bus [N m, body axes] from the estimated state."""
        q = np.asarray(q_lvlh_to_body_est, dtype=float).ravel().tolist()
        w = np.asarray(omega_body_mci_est_rad_s, dtype=float).ravel().tolist()
        n, ndot = float(lvlh_rate_rad_s), float(lvlh_accel_rad_s2)
        for name, arr, size in (("q_lvlh_to_body", q, 4), ("omega_body_mci_rad_s", w, 3)):
            if len(arr) != size or not all(map(math.isfinite, arr)):
                raise ValueError(f"{name} must be {size} finite values, got {arr}")
        if not (math.isfinite(n) and math.isfinite(ndot)):
            raise ValueError("lvlh_rate_rad_s / lvlh_accel_rad_s2 are not finite")
        norm = math.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
        if abs(norm - 1.0) > 1e-6:
            raise ValueError(f"q_lvlh_to_body has norm {norm}, expected 1 within 1e-6")
        kp, kd, J, cmd = self._constants
        tau, e_vec, e_ang, rate_err = nadir_hold(q, w, n, ndot, kp, kd, J, cmd, self.feedforward)
        return ControlOutput(np.array(tau), np.array(e_vec), e_ang, np.array(rate_err))

    @cached_property
    def _constants(self) -> tuple:
        """The gains, the inertia and the commanded attitude as lists of floats, made once."""
        return (self.gains.kp_nm_per_rad.tolist(), self.gains.kd_nms_per_rad.tolist(), self.inertia_kgm2.tolist(),
                self.q_lvlh_to_body_cmd.tolist())


def nadir_hold(q, w, n, ndot, kp, kd, J, q_cmd, feedforward: bool):
    """Eq. 28 on components (each a float, or an array of cases): ``(tau, theta lambda,
    theta, rate error)``; :meth:`NadirHoldLaw.compute` for one spacecraft, :class:`LawBatch`
    for a campaign's batch."""
    e_vec, e_ang = eigenaxis_error(q, q_cmd)
    # commanded motion: rotate with LVLH (about its z axis), seen in the *current* body axes
    z_body = rotate_to_body(q, (0.0, 0.0, 1.0))
    rate_err = [n * z_body[i] - w[i] for i in range(3)]
    tau = [kp[i] * e_vec[i] + kd[i] * rate_err[i] for i in range(3)]
    if feedforward:
        tau = [tau[i] + ndot * (J[i][0] * z_body[0] + J[i][1] * z_body[1] + J[i][2] * z_body[2])
               for i in range(3)]
    return tau, e_vec, e_ang, rate_err


class LawBatch:
    """The laws of B cases (their gains and inertias) applied at once, column by column:
    case b's torque is the one ``laws[b].compute`` gives, bit for bit."""

    def __init__(self, laws: list[NadirHoldLaw]):
        if len({law.feedforward for law in laws}) > 1:
            raise ValueError("a law batch needs one feedforward setting")
        self.laws = laws
        col = lambda a, i: np.array([x[i] for x in a])    # noqa: E731
        kp = [law.gains.kp_nm_per_rad for law in laws]
        kd = [law.gains.kd_nms_per_rad for law in laws]
        J = [law.inertia_kgm2 for law in laws]
        self.kp, self.kd = [col(kp, i) for i in range(3)], [col(kd, i) for i in range(3)]
        self.J = [[np.array([j[r, c] for j in J]) for c in range(3)] for r in range(3)]
        cmd = [law.q_lvlh_to_body_cmd for law in laws]
        self.cmd = [col(cmd, i) for i in range(4)]
        self.feedforward = laws[0].feedforward

    def compute(self, Q: np.ndarray, W: np.ndarray, n: np.ndarray, ndot: np.ndarray):
        """``(tau (B, 3), valid (B,))`` from the cases' estimated states; a case whose input
        the law refuses (not finite, not a unit quaternion) is not ``valid`` (zero torque)."""
        Q, W = np.asarray(Q, dtype=float), np.asarray(W, dtype=float)
        n, ndot = np.asarray(n, dtype=float), np.asarray(ndot, dtype=float)
        norm = np.sqrt(Q[:, 0] * Q[:, 0] + Q[:, 1] * Q[:, 1] + Q[:, 2] * Q[:, 2] + Q[:, 3] * Q[:, 3])
        valid = (np.isfinite(Q).all(axis=1) & np.isfinite(W).all(axis=1) & np.isfinite(n) & np.isfinite(ndot)
                 & (np.abs(norm - 1.0) <= 1e-6))
        tau, *_ = nadir_hold([Q[:, i] for i in range(4)], [W[:, i] for i in range(3)], n, ndot, self.kp, self.kd,
                             self.J, self.cmd, self.feedforward)
        return np.where(valid[:, None], np.stack(tau, axis=1), 0.0), valid
