"""The reaction control thrusters (``ros_ws/config/thrusters.yaml``): what a set of on-times
does to the vehicle in one control period.

Each thruster ``i`` pushes the vehicle with ``F`` [N] along its unit ``d_i`` from its point
``r_i`` (bus frame), for an on-time ``t_i`` within the period ``dt``; a command shorter than
the minimum on-time gives no pulse, a longer one than the period is cut to it. The vehicle gets,
as the mean over the period that the plant's zero-order hold applies,

    torque = F / dt * sum_i t_i (r_i - c) x d_i        about the vehicle's centre of mass c
    force  = F / dt * sum_i t_i d_i                    (body axes)

and uses ``F t_i / (Isp g0)`` of propellant per pulse. Where a pulse starts inside the period
is neglected (the torque's impulse is exact; its timing within 0.1 s is not), and so are the
propellant's mass change on the inertia and the force's effect on the orbit: an off-loading of
10 N m s by pairs a metre from the centre of mass fires about 10 N s, a velocity change of
about 0.01 m/s on Mars Express's mass, which moves it along its orbit by at most
``6 pi dv / n`` (Clohessy-Wiltshire), of the order of a kilometre an orbit
(:func:`orbit_drift_bound_m`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Mapping

import numpy as np

from ..params import ParameterError, require, require_vector

#: standard gravity [m/s^2] (ISO 80000-3), the specific impulse's unit
G0_M_S2 = 9.80665


@dataclass(frozen=True)
class Thruster:
    name: str
    position_bus_m: np.ndarray      # where it pushes, bus frame
    direction_body: np.ndarray      # unit: the force on the vehicle (the plume the other way)


@dataclass(frozen=True)
class ThrusterParams:
    units: tuple
    thrust_n: float
    isp_s: float
    min_on_time_s: float

    @classmethod
    def from_dict(cls, p: Mapping) -> "ThrusterParams":
        units = p.get("thrusters", {}).get("units") if isinstance(p.get("thrusters"), Mapping) else None
        if not isinstance(units, Mapping) or not units:
            raise ParameterError("parameter 'thrusters.units': a mapping of thruster names to their position_bus_m "
                                 "and direction_body (thrusters.yaml)")
        out = []
        for name in sorted(units):
            f = f"thrusters.units.{name}"
            d = require_vector(p, f"{f}.direction_body", 3, -1.0, 1.0)
            if abs(float(np.linalg.norm(d)) - 1.0) > 1e-9:
                raise ParameterError(f"parameter '{f}.direction_body' = {d.tolist()}: a unit vector is needed "
                                     f"(its norm is {np.linalg.norm(d):.6g})")
            out.append(Thruster(name, require_vector(p, f"{f}.position_bus_m", 3, -20.0, 20.0), d))
        return cls(tuple(out), require(p, "thrusters.thrust_n", 1e-3, 1e4), require(p, "thrusters.isp_s", 1.0, 1e4),
                   require(p, "thrusters.min_on_time_s", 0.0, 10.0))


class ThrusterSet:
    """The thrusters of ``p`` on a vehicle whose centre of mass is at ``com_bus_m`` (bus frame)."""

    def __init__(self, p: ThrusterParams, com_bus_m=(0.0, 0.0, 0.0)):
        self.p = p
        self.names = [u.name for u in p.units]
        self.D = np.array([u.direction_body for u in p.units]).T                     # 3 x n
        R = np.array([u.position_bus_m for u in p.units]).T - np.asarray(com_bus_m, dtype=float)[:, None]
        self.arm = np.cross(R.T, self.D.T).T                                          # 3 x n: torque per N [m]

    @property
    def n(self) -> int:
        return self.D.shape[1]

    def pulses(self, on_time_s, dt: float) -> np.ndarray:
        """The on-times the thrusters fire for a command: each in ``[min_on_time_s, dt]`` or 0."""
        t = np.asarray(on_time_s, dtype=float)
        if t.shape != (self.n,) or not np.all(np.isfinite(t)):
            raise ValueError(f"thruster on-times: {self.n} finite numbers expected, got {np.asarray(on_time_s).tolist()}")
        t = np.clip(t, 0.0, dt)
        return np.where(t < self.p.min_on_time_s, 0.0, t)

    def mean_torque_force(self, pulses_s: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """The torque [N m] about the centre of mass and the force [N], body axes, each the mean
        over the period ``dt`` of the fired ``pulses_s``."""
        k = self.p.thrust_n / dt
        return k * (self.arm @ pulses_s), k * (self.D @ pulses_s)

    def fire(self, on_time_s, dt: float) -> tuple[np.ndarray, np.ndarray]:
        """A period's command fired: ``(pulses [s], mean torque [N m] about the centre of
        mass, body axes)`` (:meth:`pulses`, :meth:`mean_torque_force`), the plant node's and
        the in-process loop's one arithmetic."""
        p = self.pulses(on_time_s, dt)
        return p, self.mean_torque_force(p, dt)[0]

    def propellant_kg(self, pulses_s: np.ndarray) -> float:
        """The propellant the fired pulses use [kg]."""
        return float(self.p.thrust_n * np.sum(pulses_s) / (self.p.isp_s * G0_M_S2))


def orbit_drift_bound_m(impulse_ns: float, mass_kg: float, mean_motion_rad_s: float) -> float:
    """The along-track drift after one orbit of a velocity change ``impulse / mass`` applied all
    along the track (the worst direction), by Clohessy-Wiltshire: ``6 pi dv / n`` [m]."""
    return 6.0 * math.pi * (impulse_ns / mass_kg) / mean_motion_rad_s
