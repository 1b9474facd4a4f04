"""Safe mode: Sun acquisition on the thrusters, the sun sensors and the gyros (no ROS).

The attitude knowledge is not trusted: the law reads the body rate (the gyros, bias removed
when the estimator has a bias) and the Sun direction the coarse sun sensors give (the mean of
the valid heads; between their samples, and for a while once it leaves their fields, the last
one turned by the measured rate). It turns the safe-mode axis ``sun_axis_body`` onto the Sun and damps the
rates,

    tau = kp theta e - kd omega,    e = (a x s) / |a x s|,  theta = angle(a, s)

and, with no Sun in any sensor's field, it damps the rates to a search spin of
``search_rate_rad_s`` about body Z, then about body Y after each half turn (the two heads, back
to back along X, have then looked all round but for the two caps about the spin axis, which
the other spin sees). The torque is limited to
``max_torque_nm`` and given by the thrusters (pulse-width modulated within the control period,
never shorter than their minimum pulse: :class:`.thrusters.ThrusterAllocator`); inside the
dead band (``deadband_rad`` and ``deadband_rad_s``) nothing fires. The wheels are commanded
nothing. The Sun is *acquired* once the angle and the rate have stayed below ``acquired_rad``
and ``acquired_rad_s`` for ``acquired_s``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Mapping

import numpy as np

from .config import ConfigError, number, vector


@dataclass(frozen=True)
class SafeParams:
    sun_axis_body: np.ndarray
    kp_nm_per_rad: float
    kd_nms_per_rad: float
    max_torque_nm: float
    deadband_rad: float
    deadband_rad_s: float
    search_rate_rad_s: float
    acquired_rad: float
    acquired_rad_s: float
    acquired_s: float
    sun_memory_s: float

    @classmethod
    def from_dict(cls, p: Mapping) -> "SafeParams":
        a = vector(p, "modes.safe.sun_axis_body", 3)
        if abs(float(np.linalg.norm(a)) - 1.0) > 1e-6:
            raise ConfigError(f"parameter 'modes.safe.sun_axis_body' = {a.tolist()}: must be a unit vector")
        s = "modes.safe."
        return cls(a, number(p, s + "kp_nm_per_rad", 0.0, 1e5), number(p, s + "kd_nms_per_rad", 0.0, 1e6),
                   number(p, s + "max_torque_nm", 1e-3, 1e3), number(p, s + "deadband_rad", 0.0, 1.0),
                   number(p, s + "deadband_rad_s", 0.0, 0.1), number(p, s + "search_rate_rad_s", 1e-5, 0.1),
                   number(p, s + "acquired_rad", 1e-4, 1.0), number(p, s + "acquired_rad_s", 1e-7, 0.1),
                   number(p, s + "acquired_s", 0.0, 1e5), number(p, s + "sun_memory_s", 0.0, 1e5))


class SunAcquisition:
    """The safe mode's law, a control period at a time (:meth:`torque`)."""

    def __init__(self, p: SafeParams, dt_s: float):
        self.p, self.dt = p, float(dt_s)
        self.angle_rad = math.nan        # the Sun's angle from the axis (NaN: not seen)
        self.reset()

    def reset(self) -> None:
        """Safe mode starts (again): no search done, nothing acquired, no Sun seen yet."""
        self.t_search = 0.0              # time spent searching (no Sun)
        self.t_good = 0.0                # time within the acquisition bounds
        self.acquired = False
        self.sun_body = None             # the Sun's direction as last seen, carried along
        self.unseen_s = 0.0              # how long every head has said it is out of view

    def observe(self, sun: list, omega_body_rad_s) -> np.ndarray | None:
        """The Sun's direction in body axes now, from the step's readings ``(name, t_s, valid,
        sun_body)``: their mean when one is valid; else the last one seen carried along by the
        gyros' rate (a fixed direction seen from a turning body): between the heads' samples,
        and for ``sun_memory_s`` once they all say it left their fields (a turn that overshoots
        the field's edge comes back to it); then None (the search)."""
        seen = self.sun_direction(sun) if sun else None
        if seen is not None:
            self.sun_body, self.unseen_s = seen, 0.0
            return seen
        if sun:                              # every head says: not in my field of view
            self.unseen_s += self.dt
        if self.sun_body is not None and self.unseen_s <= self.p.sun_memory_s:
            w = np.asarray(omega_body_rad_s, dtype=float)
            s = self.sun_body - np.cross(w, self.sun_body) * self.dt
            self.sun_body = s / float(np.linalg.norm(s))
        else:
            self.sun_body = None
        return self.sun_body

    @staticmethod
    def sun_direction(sun: list) -> np.ndarray | None:
        """The mean of the valid heads' unit vectors (body axes), or None."""
        v = [np.asarray(s, dtype=float) for _, _, ok, s in sun if ok]
        if not v:
            return None
        m = np.sum(v, axis=0)
        n = float(np.linalg.norm(m))
        return m / n if n > 0 else None

    def torque(self, omega_body_rad_s, sun_body) -> np.ndarray:
        """The torque wanted on the bus [N m] from the body rate [rad/s] and the Sun's direction
        (unit, body axes; None: not seen)."""
        p = self.p
        w = np.asarray(omega_body_rad_s, dtype=float)
        a = p.sun_axis_body
        if sun_body is None:
            self.angle_rad = math.nan
            half = math.pi / p.search_rate_rad_s       # half a turn: the back-to-back heads have seen all
            axis = np.array([0.0, 0.0, 1.0]) if int(self.t_search // half) % 2 == 0 else np.array([0.0, 1.0, 0.0])
            self.t_search += self.dt
            self.t_good = 0.0
            tau = -p.kd_nms_per_rad * (w - p.search_rate_rad_s * axis)
        else:
            s = np.asarray(sun_body, dtype=float)
            c = np.cross(a, s)
            sn = float(np.linalg.norm(c))
            th = math.atan2(sn, float(a @ s))
            self.angle_rad = th
            e = c / sn if sn > 1e-12 else np.zeros(3)
            rate = float(np.linalg.norm(w))
            good = th < p.acquired_rad and rate < p.acquired_rad_s
            self.t_good = self.t_good + self.dt if good else 0.0
            if self.t_good >= p.acquired_s - 1e-9:
                self.acquired = True
            if th < p.deadband_rad and rate < p.deadband_rad_s:
                return np.zeros(3)
            tau = p.kp_nm_per_rad * th * e - p.kd_nms_per_rad * w
        m = float(np.linalg.norm(tau))
        return tau * (p.max_torque_nm / m) if m > p.max_torque_nm else tau
