"""Guidance of the flight software's pointing modes (no ROS): the commanded attitude, rate and
acceleration of an inertial hold and of an eigenaxis slew, and the tracking law that follows
them (eq. 28 of the paper, with the commanded motion of the mode in place of the LVLH frame's).

A pointing is given in a reference frame: ``mci`` (an inertial target, e.g. the high-gain
antenna to Earth) or ``lvlh`` (nadir: the LVLH frame itself, which turns at the orbit rate).
An eigenaxis slew turns the body from its attitude at the slew's start onto the target about
one fixed axis, along a trapezoidal angle profile: the acceleration ``max_accel_rad_s2`` up to
the rate ``max_rate_rad_s``, the rate held, and the same deceleration (a triangle when the angle
is too small to reach the rate). The limits are the software's parameters (modes.yaml), chosen
so that the wheels can give the torque and hold the momentum.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Mapping, Sequence

from .attitude import eigenaxis_error, quat_inverse, quat_product, rotate_to_body
from .config import ConfigError, number

IDENTITY = (0.0, 0.0, 0.0, 1.0)


def unit_quaternion(v, field: str) -> tuple:
    """``v`` as a unit quaternion ``(x, y, z, w)``; ConfigError naming ``field`` when it is not
    four finite numbers of norm 1 (to 1e-6): not a rotation."""
    try:
        q = tuple(float(x) for x in v)
    except (TypeError, ValueError):
        raise ConfigError(f"{field} = {v!r}: allowed four numbers x, y, z, w of norm 1 (a rotation)") from None
    if len(q) != 4 or not all(map(math.isfinite, q)):
        raise ConfigError(f"{field} = {v!r}: allowed four numbers x, y, z, w of norm 1 (a rotation)")
    n = math.sqrt(sum(x * x for x in q))
    if abs(n - 1.0) > 1e-6:
        raise ConfigError(f"{field} = {list(q)}: norm {n:.6g}, not a rotation (allowed: norm 1 within 1e-6)")
    return tuple(x / n for x in q)


@dataclass(frozen=True)
class SlewLimits:
    max_rate_rad_s: float
    max_accel_rad_s2: float

    @classmethod
    def from_dict(cls, p: Mapping) -> "SlewLimits":
        return cls(number(p, "modes.slew.max_rate_rad_s", 1e-6, 0.1),
                   number(p, "modes.slew.max_accel_rad_s2", 1e-7, 0.01))


@dataclass(frozen=True)
class Slew:
    """An eigenaxis slew in frame ``ref`` from ``q_ref_to_start`` to ``q_ref_to_target``,
    starting at ``t0_s``. ``axis`` is the eigenaxis in the start attitude's axes (= the target's)."""

    ref: str
    t0_s: float
    q_ref_to_start: tuple
    q_ref_to_target: tuple
    axis: tuple
    angle_rad: float
    limits: SlewLimits

    @classmethod
    def plan(cls, ref: str, t0_s: float, q_ref_to_start: Sequence, q_ref_to_target: Sequence,
             limits: SlewLimits) -> "Slew":
        e, ang = eigenaxis_error(tuple(float(x) for x in q_ref_to_start), tuple(float(x) for x in q_ref_to_target))
        axis = (1.0, 0.0, 0.0) if ang == 0.0 else tuple(x / ang for x in e)
        return cls(ref, float(t0_s), tuple(q_ref_to_start), tuple(q_ref_to_target), axis, float(ang), limits)

    @property
    def accel_s(self) -> float:
        """How long the acceleration lasts [s] (and the deceleration)."""
        a, w = self.limits.max_accel_rad_s2, self.limits.max_rate_rad_s
        return min(w / a, math.sqrt(self.angle_rad / a))

    @property
    def duration_s(self) -> float:
        a = self.limits.max_accel_rad_s2
        ta = self.accel_s
        coast = (self.angle_rad - a * ta * ta) / (a * ta) if ta > 0 else 0.0
        return 2.0 * ta + max(coast, 0.0)

    def profile(self, t_s: float) -> tuple[float, float, float]:
        """The angle turned [rad], its rate [rad/s] and acceleration [rad/s^2] at ``t_s``."""
        a = self.limits.max_accel_rad_s2
        ta, T = self.accel_s, self.duration_s
        t = min(max(t_s - self.t0_s, 0.0), T)
        w = a * ta
        if t < ta:
            return 0.5 * a * t * t, a * t, a
        if t < T - ta:
            return 0.5 * a * ta * ta + w * (t - ta), w, 0.0
        r = T - t
        if r <= 0.0:
            return self.angle_rad, 0.0, 0.0
        return self.angle_rad - 0.5 * a * r * r, a * r, -a

    def command(self, t_s: float):
        """``(q_ref_to_cmd, omega_cmd, alpha_cmd)`` at ``t_s``: the commanded attitude in the
        reference frame, and its rate and acceleration relative to it, in the commanded axes."""
        th, w, al = self.profile(t_s)
        if t_s - self.t0_s >= self.duration_s:
            return self.q_ref_to_target, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
        s, c = math.sin(0.5 * th), math.cos(0.5 * th)
        turn = (self.axis[0] * s, self.axis[1] * s, self.axis[2] * s, c)
        q = quat_product(self.q_ref_to_start, turn)
        return q, tuple(x * w for x in self.axis), tuple(x * al for x in self.axis)

    def done(self, t_s: float) -> bool:
        return t_s - self.t0_s >= self.duration_s


def track(q_ref_to_body, omega_body_mci_rad_s, q_ref_to_cmd, omega_cmd, alpha_cmd, ref_rate_rad_s: float,
          ref_accel_rad_s2: float, kp, kd, J):
    """Eq. 28 following a commanded motion: ``(tau, theta lambda, theta, rate error)`` (body
    axes). The reference frame turns about its z axis at ``ref_rate_rad_s`` relative to
    inertial (LVLH: the orbit rate; MCI: 0); the commanded attitude moves relative to it at
    ``omega_cmd`` (commanded axes), accelerating at ``alpha_cmd``. As the nadir law, the
    commanded motion is seen in the current body axes."""
    q, w = tuple(float(x) for x in q_ref_to_body), [float(x) for x in omega_body_mci_rad_s]
    e_vec, e_ang = eigenaxis_error(q, q_ref_to_cmd)
    z_body = rotate_to_body(q, (0.0, 0.0, 1.0))
    q_cmd_to_body = quat_product(quat_inverse(q_ref_to_cmd), q)
    w_rel = rotate_to_body(q_cmd_to_body, omega_cmd)
    a_rel = rotate_to_body(q_cmd_to_body, alpha_cmd)
    n, ndot = float(ref_rate_rad_s), float(ref_accel_rad_s2)
    rate_err = [n * z_body[i] + w_rel[i] - w[i] for i in range(3)]
    acc = [ndot * z_body[i] + a_rel[i] for i in range(3)]
    tau = [kp[i] * e_vec[i] + kd[i] * rate_err[i] + (J[i][0] * acc[0] + J[i][1] * acc[1] + J[i][2] * acc[2])
           for i in range(3)]
    return tau, e_vec, e_ang, rate_err
