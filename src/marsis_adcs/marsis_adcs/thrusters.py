"""The flight software's thruster allocation and wheel off-loading (a library, no ROS).

Thrusters only push, so a torque is made of non-negative on-times: the allocation takes the
on-times ``t >= 0`` whose torque impulse ``F sum_i t_i a_i`` is nearest the one asked
(non-negative least squares), scaled down as a whole if one would outlast the period (the
direction kept), and drops a pulse shorter than the minimum on-time. The off-loading law asks
the external torque ``-k (h - h_target)`` of the wheels' momentum ``h`` (body axes), limited to
``max_torque_nm``, from when ``|h|`` exceeds ``start_nms`` until it is below ``stop_nms``; the
wheels hold the attitude meanwhile (the thrusters' torque is fed forward to them, so that they
take the momentum as it is removed).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import numpy as np

from .config import ConfigError, number, vector


@dataclass(frozen=True)
class ThrusterConfig:
    names: tuple
    arm_body_m: np.ndarray          # 3 x n: each thruster's torque per newton about the centre of mass
    thrust_n: float
    min_on_time_s: float

    @classmethod
    def from_dict(cls, p: Mapping, com_bus_m=(0.0, 0.0, 0.0)) -> "ThrusterConfig":
        units = (p.get("thrusters") or {}).get("units")
        if not isinstance(units, Mapping) or not units:
            raise ConfigError("parameter 'thrusters.units': a mapping of thruster names (thrusters.yaml)")
        names = tuple(sorted(units))
        arms = []
        for n in names:
            r = vector(p, f"thrusters.units.{n}.position_bus_m", 3) - np.asarray(com_bus_m, dtype=float)
            d = vector(p, f"thrusters.units.{n}.direction_body", 3)
            if abs(float(np.linalg.norm(d)) - 1.0) > 1e-9:
                raise ConfigError(f"parameter 'thrusters.units.{n}.direction_body' must be a unit vector")
            arms.append(np.cross(r, d))
        A = np.array(arms).T
        if np.linalg.matrix_rank(A, tol=1e-9) < 3:
            raise ConfigError("parameter 'thrusters.units': the thrusters' torques must span 3-D space")
        return cls(names, A, number(p, "thrusters.thrust_n", 1e-3, 1e4), number(p, "thrusters.min_on_time_s", 0.0, 10.0))


def allocate_thrusters(cfg: ThrusterConfig, torque_body_nm, dt: float) -> np.ndarray:
    """On-times [s] (one per thruster, in ``cfg.names`` order) whose mean torque over ``dt`` is
    nearest ``torque_body_nm`` [N m]; a pulse shorter than the minimum on-time is dropped."""
    return _on_times(cfg, np.asarray(torque_body_nm, dtype=float) * dt, dt)


def _on_times(cfg: ThrusterConfig, impulse_nms: np.ndarray, dt: float) -> np.ndarray:
    from scipy.optimize import nnls
    if not np.any(impulse_nms):
        return np.zeros(len(cfg.names))
    t, _ = nnls(cfg.thrust_n * cfg.arm_body_m, impulse_nms)
    longest = float(t.max())
    if longest > dt:
        t = t * (dt / longest)
    return np.where(t < cfg.min_on_time_s, 0.0, t)


class ThrusterAllocator:
    """:func:`allocate_thrusters` with a memory: the torque impulse a period could not give
    (pulses below the minimum on-time, a cut at the period's end) is asked again in the next,
    so that small demands are met by minimum pulses now and then instead of never (the
    pulse-frequency half of pulse-width pulse-frequency modulation)."""

    def __init__(self, cfg: ThrusterConfig):
        self.cfg = cfg
        self.carry_nms = np.zeros(3)

    def on_times(self, torque_body_nm, dt: float) -> np.ndarray:
        tau = np.asarray(torque_body_nm, dtype=float)
        if not np.any(tau):
            self.carry_nms = np.zeros(3)            # nothing asked: nothing owed
            return np.zeros(len(self.cfg.names))
        want = tau * dt + self.carry_nms
        t = _on_times(self.cfg, want, dt)
        self.carry_nms = want - self.cfg.thrust_n * (self.cfg.arm_body_m @ t)
        return t


@dataclass(frozen=True)
class UnloadingParams:
    start_nms: float                # |h| that starts an off-loading
    stop_nms: float                 # |h| that ends it
    gain_per_s: float               # k: the torque asked per N m s of momentum left
    max_torque_nm: float            # its limit

    @classmethod
    def from_dict(cls, p: Mapping) -> "UnloadingParams":
        u = cls(number(p, "unloading.start_nms", 0.0, 1e4), number(p, "unloading.stop_nms", 0.0, 1e4),
                number(p, "unloading.gain_per_s", 1e-6, 10.0), number(p, "unloading.max_torque_nm", 1e-4, 100.0))
        if u.stop_nms >= u.start_nms:
            raise ConfigError(f"parameter 'unloading.stop_nms' = {u.stop_nms:g}: must be below unloading.start_nms "
                              f"= {u.start_nms:g} (the off-loading ends below where it starts)")
        return u


class Unloading:
    """The off-loading's state: ``torque(h)`` each step, the external torque wanted [N m]."""

    def __init__(self, p: UnloadingParams):
        self.p = p
        self.active = False

    def torque(self, h_body_nms) -> np.ndarray:
        h = np.asarray(h_body_nms, dtype=float)
        size = float(np.linalg.norm(h))
        if not self.active and size > self.p.start_nms:
            self.active = True
        elif self.active and size < self.p.stop_nms:
            self.active = False
        if not self.active:
            return np.zeros(3)
        tau = -self.p.gain_per_s * h
        m = float(np.linalg.norm(tau))
        return tau * (self.p.max_torque_nm / m) if m > self.p.max_torque_nm else tau


class Unloader:
    """The off-loading a control period at a time, from the software's parameters
    (``thrusters``, ``unloading``; ``unloading.com_bus_m`` the centre of mass it assumes):
    :meth:`step` gives the thrusters' on-times and the torque they will put on the bus, which
    the wheels' command then leaves out (they hold the attitude, so they take the momentum)."""

    def __init__(self, parameters: Mapping):
        self.cfg = ThrusterConfig.from_dict(parameters, vector(parameters, "unloading.com_bus_m", 3))
        self.alloc = ThrusterAllocator(self.cfg)
        self.law = Unloading(UnloadingParams.from_dict(parameters))

    @property
    def active(self) -> bool:
        return self.law.active

    def step(self, wheel_momentum_body_nms, dt: float) -> tuple[np.ndarray, np.ndarray]:
        t = self.alloc.on_times(self.law.torque(wheel_momentum_body_nms), dt)
        return t, self.cfg.thrust_n * (self.cfg.arm_body_m @ t) / dt
