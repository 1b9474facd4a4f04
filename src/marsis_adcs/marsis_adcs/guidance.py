"""Guidance of the flight software's pointing modes (no ROS): the commanded attitude, rate and
acceleration of an inertial hold and of an eigenaxis slew, and the tracking law that follows
them (eq. 28 of the paper, with the commanded motion of the mode in place of the LVLH frame's).

A mode change is a sequence of segments in inertial space, each continuous in attitude and
rate with the next, so that the commanded motion never jumps:

- an eigenaxis slew (:class:`Slew`) turns the commanded attitude from one inertial attitude
  at rest onto another, about one fixed axis, along a trapezoidal angle profile: the
  acceleration ``max_accel_rad_s2`` up to the rate ``max_rate_rad_s``, the rate held, and the
  same deceleration (a triangle when the angle is too small to reach the rate);
- a spin (:class:`Spin`) about a fixed axis from one rate to another at the same acceleration:
  leaving nadir, the commanded attitude (the LVLH frame, which turns at the orbit rate about
  the orbit normal) is brought to rest inertially; joining nadir, it is brought up to the
  orbit rate, aimed so that it ends on the LVLH frame.

The limits are the software's parameters (modes.yaml), chosen so that the wheels can give the
torque and hold the momentum.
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


def turned(q_mci_to_start, axis, profile: tuple):
    """``(q_mci_to_cmd, omega_cmd, alpha_cmd)``: the start attitude turned about ``axis`` (its
    own axes) by a profile's ``(angle, rate, acceleration)``; rate and acceleration in the
    commanded axes (the axis is the same in both)."""
    th, w, al = profile
    s, c = math.sin(0.5 * th), math.cos(0.5 * th)
    q = quat_product(q_mci_to_start, (axis[0] * s, axis[1] * s, axis[2] * s, c))
    return q, tuple(x * w for x in axis), tuple(x * al for x in axis)


@dataclass(frozen=True)
class Slew:
    """An eigenaxis slew from ``q_mci_to_start`` to ``q_mci_to_target``, both at rest
    inertially, starting at ``t0_s``. ``axis`` is the eigenaxis in the start attitude's axes
    (= the target's)."""

    t0_s: float
    q_mci_to_start: tuple
    q_mci_to_target: tuple
    axis: tuple
    angle_rad: float
    limits: SlewLimits

    @classmethod
    def plan(cls, t0_s: float, q_mci_to_start: Sequence, q_mci_to_target: Sequence, limits: SlewLimits) -> "Slew":
        e, ang = eigenaxis_error(tuple(float(x) for x in q_mci_to_start), tuple(float(x) for x in q_mci_to_target))
        axis = (1.0, 0.0, 0.0) if ang == 0.0 else tuple(x / ang for x in e)
        return cls(float(t0_s), tuple(q_mci_to_start), tuple(q_mci_to_target), axis, float(ang), limits)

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
        """``(q_mci_to_cmd, omega_cmd, alpha_cmd)`` at ``t_s`` (:func:`turned`); from its end,
        the target itself, at rest."""
        if t_s - self.t0_s >= self.duration_s:
            return self.q_mci_to_target, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
        return turned(self.q_mci_to_start, self.axis, self.profile(t_s))

    def done(self, t_s: float) -> bool:
        return t_s - self.t0_s >= self.duration_s


@dataclass(frozen=True)
class Spin:
    """The commanded attitude turning about the fixed ``axis`` (the start attitude's axes)
    from ``rate0`` to ``rate1`` [rad/s] at ``accel`` [rad/s^2], from ``q_mci_to_start`` at ``t0_s``."""

    t0_s: float
    q_mci_to_start: tuple
    axis: tuple
    rate0: float
    rate1: float
    accel: float

    @property
    def duration_s(self) -> float:
        return abs(self.rate1 - self.rate0) / self.accel

    @property
    def angle_rad(self) -> float:
        return 0.5 * (self.rate0 + self.rate1) * self.duration_s

    def profile(self, t_s: float) -> tuple[float, float, float]:
        t = min(max(t_s - self.t0_s, 0.0), self.duration_s)
        a = math.copysign(self.accel, self.rate1 - self.rate0)
        if t_s - self.t0_s >= self.duration_s:
            return self.angle_rad + self.rate1 * (t_s - self.t0_s - self.duration_s), self.rate1, 0.0
        return self.rate0 * t + 0.5 * a * t * t, self.rate0 + a * t, a

    def command(self, t_s: float):
        return turned(self.q_mci_to_start, self.axis, self.profile(t_s))

    def done(self, t_s: float) -> bool:
        return t_s - self.t0_s >= self.duration_s

    @property
    def end(self) -> tuple:
        return self.command(self.t0_s + self.duration_s)[0]


def leave_nadir(t0_s: float, q_mci_to_lvlh, lvlh_rate_rad_s: float, limits: SlewLimits) -> Spin:
    """The nadir command (the LVLH frame) brought to rest inertially: a spin about the orbit
    normal (LVLH z) from the orbit rate down to zero."""
    return Spin(float(t0_s), tuple(q_mci_to_lvlh), (0.0, 0.0, 1.0), float(lvlh_rate_rad_s), 0.0,
                limits.max_accel_rad_s2)


@dataclass(frozen=True)
class KeplerOrbit:
    """The navigation solution's orbit (position, velocity, GM): the on-board prediction of the
    LVLH frame ahead, by Kepler's equation (two bodies: as the plant's orbit)."""

    r_mci_m: tuple
    v_mci_m_s: tuple
    mu_m3_s2: float

    def true_anomaly_change(self, dt_s: float) -> float:
        """How far the true anomaly turns in ``dt_s`` [rad] (elliptic orbits)."""
        r, v, mu = [float(x) for x in self.r_mci_m], [float(x) for x in self.v_mci_m_s], float(self.mu_m3_s2)
        rn = math.sqrt(sum(x * x for x in r))
        v2 = sum(x * x for x in v)
        rv = sum(a * b for a, b in zip(r, v))
        a = 1.0 / (2.0 / rn - v2 / mu)
        ecosE, esinE = 1.0 - rn / a, rv / math.sqrt(mu * a)
        e = math.hypot(ecosE, esinE)
        E0 = math.atan2(esinE, ecosE) if e > 0 else 0.0
        M1 = E0 - e * math.sin(E0) + math.sqrt(mu / a ** 3) * dt_s
        E = M1
        for _ in range(50):                       # Newton on Kepler's equation
            d = (E - e * math.sin(E) - M1) / (1.0 - e * math.cos(E))
            E -= d
            if abs(d) < 1e-15:
                break
        nu = lambda x: 2.0 * math.atan2(math.sqrt(1.0 + e) * math.sin(x / 2.0), math.sqrt(1.0 - e) * math.cos(x / 2.0))  # noqa: E731
        dnu = nu(E) - nu(E0)
        return dnu + 2.0 * math.pi * round((M1 - (E0 - e * math.sin(E0)) - dnu) / (2.0 * math.pi))

    def lvlh_ahead(self, q_mci_to_lvlh, dt_s: float) -> tuple:
        """The LVLH frame ``dt_s`` ahead: turned about its z axis (the orbit normal) by the
        true anomaly's change."""
        th = self.true_anomaly_change(dt_s)
        return quat_product(tuple(q_mci_to_lvlh), (0.0, 0.0, math.sin(0.5 * th), math.cos(0.5 * th)))

    def rate_ahead(self, dt_s: float, h: float = 0.5) -> float:
        """The LVLH frame's rate ``dt_s`` ahead [rad/s] (the true anomaly's, by a central difference)."""
        return (self.true_anomaly_change(dt_s + h) - self.true_anomaly_change(dt_s - h)) / (2.0 * h)


def join_nadir(now_s: float, t0_s: float, q_mci_to_start, q_mci_to_lvlh, orbit: KeplerOrbit,
               limits: SlewLimits):
    """``[slew, spin]`` from an inertial attitude at rest at ``t0_s`` to nadir: a slew to where
    the spin up to the orbit rate must start so as to end on the LVLH frame (the spin lags the
    frame by n^2 / (2 a), so the slew aims at the frame half the spin's time ahead of its end),
    on the orbit as Kepler's equation predicts it from ``now_s`` (``q_mci_to_lvlh`` and
    ``orbit`` are now's). The slew's length moves its end and so its aim: iterated to a fixed
    point (the map contracts by about the orbit rate over the slew rate, 0.6 here), to 1 us."""
    a = limits.max_accel_rad_s2
    end, n = t0_s, orbit.rate_ahead(t0_s - now_s)
    for _ in range(100):
        tau = abs(n) / a
        aim = orbit.lvlh_ahead(q_mci_to_lvlh, end + 0.5 * tau - now_s)
        slew = Slew.plan(t0_s, q_mci_to_start, aim, limits)
        was, end = end, t0_s + slew.duration_s
        n = orbit.rate_ahead(end + 0.5 * tau - now_s)
        if abs(end - was) < 1e-6:
            break
    else:
        raise ValueError("the way back to nadir did not converge (the orbit turns faster than the slews)")
    return [slew, Spin(end, aim, (0.0, 0.0, 1.0), 0.0, float(n), a)]


def track(q_mci_to_body, omega_body_mci_rad_s, q_mci_to_cmd, omega_cmd, alpha_cmd, kp, kd, J):
    """Eq. 28 following a commanded motion in inertial space: ``(tau, theta lambda, theta,
    rate error)`` (body axes); the commanded attitude moves at ``omega_cmd`` (its own axes),
    accelerating at ``alpha_cmd``. As the nadir law, the commanded motion is seen in the
    current body axes."""
    q, w = tuple(float(x) for x in q_mci_to_body), [float(x) for x in omega_body_mci_rad_s]
    e_vec, e_ang = eigenaxis_error(q, q_mci_to_cmd)
    q_cmd_to_body = quat_product(quat_inverse(q_mci_to_cmd), q)
    w_rel = rotate_to_body(q_cmd_to_body, omega_cmd)
    acc = rotate_to_body(q_cmd_to_body, alpha_cmd)
    rate_err = [w_rel[i] - w[i] for i in range(3)]
    tau = [kp[i] * e_vec[i] + kd[i] * rate_err[i] + (J[i][0] * acc[0] + J[i][1] * acc[1] + J[i][2] * acc[2])
           for i in range(3)]
    return tau, e_vec, e_ang, rate_err
