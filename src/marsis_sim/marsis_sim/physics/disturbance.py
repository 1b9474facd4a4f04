"""Torque profiles of the disturbance node (no ROS).

``profile.kind``:
  * ``doublet``: +amplitude for ``pulse_s``, then -amplitude for ``pulse_s`` (net zero
    momentum). The paper's default: 0.33 N m, 6 s + 6 s, on the pitch (body Z) axis.
  * ``pulse``: +amplitude for ``pulse_s``.
  * ``sine``: amplitude * sin(2 pi f (t - start)) for ``cycles`` cycles.
  * ``piecewise``: amplitude * ``levels[i]`` over the i-th interval of ``pulse_s`` (levels in
    [-1, 1]: a profile bounded by the amplitude; the worst-case search's disturbance).
  * ``none``: zero.
All start at ``start_s`` (simulation time) on the unit body ``axis``. The node holds the
profile over each step: the value at the step's midpoint ``t_k + dt/2`` applies over
``[t_k, t_k + dt)``, so that edges on the step grid are not at the mercy of rounding.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import numpy as np

from ..params import ParameterError, require, require_vector
from .epoch import ros_parts

KINDS = ("doublet", "pulse", "sine", "piecewise", "none")
MAX_LEVELS = 10000
ROUTES = ("wheels", "external")


@dataclass(frozen=True)
class TorqueProfile:
    kind: str
    axis_body: np.ndarray
    amplitude_nm: float
    start_s: float
    pulse_s: float = 0.0
    frequency_hz: float = 0.0
    cycles: float = 0.0
    route: str = "wheels"
    levels: tuple = ()

    @classmethod
    def from_dict(cls, p: Mapping) -> "TorqueProfile":
        kind = require(p, "profile.kind", kind=str)
        if kind not in KINDS:
            raise ParameterError(f"parameter 'profile.kind' = {kind!r}: allowed {KINDS}")
        route = require(p, "profile.route", kind=str, default="wheels")
        if route not in ROUTES:
            raise ParameterError(f"parameter 'profile.route' = {route!r}: allowed {ROUTES}")
        axis = require_vector(p, "profile.axis_body", 3, -1.0, 1.0)
        if abs(np.linalg.norm(axis) - 1.0) > 1e-9:
            raise ParameterError(f"parameter 'profile.axis_body' must be a unit vector, got {axis}")
        levels = require_vector(p, "profile.levels", None, -1.0, 1.0, default=[0.0])
        if levels.size > MAX_LEVELS:
            raise ParameterError(f"parameter 'profile.levels' has {levels.size} values: allowed at most {MAX_LEVELS}")
        pulse = require(p, "profile.pulse_s", 0.0, 1e6, default=0.0)
        if kind == "piecewise" and pulse <= 0:
            raise ParameterError(f"parameter 'profile.pulse_s' = {pulse}: a piecewise profile needs its "
                                 f"intervals' length > 0")
        return cls(kind, axis, require(p, "profile.amplitude_nm", -100.0, 100.0),
                   require(p, "profile.start_s", -1e7, 1e7), pulse,
                   require(p, "profile.frequency_hz", 0.0, 1e3, default=0.0),
                   require(p, "profile.cycles", 0.0, 1e6, default=0.0), route, tuple(levels.tolist()))

    def magnitude(self, t: float) -> float:
        """Signed torque magnitude [N m] along ``axis_body`` at time ``t`` [s]."""
        s = t - self.start_s
        if self.kind == "none" or s < 0:
            return 0.0
        if self.kind == "doublet":
            return self.amplitude_nm if s < self.pulse_s else \
                (-self.amplitude_nm if s < 2 * self.pulse_s else 0.0)
        if self.kind == "pulse":
            return self.amplitude_nm if s < self.pulse_s else 0.0
        if self.kind == "sine":
            if self.frequency_hz <= 0 or s >= self.cycles / self.frequency_hz:
                return 0.0
            return self.amplitude_nm * float(np.sin(2 * np.pi * self.frequency_hz * s))
        if self.kind == "piecewise":
            i = int(s // self.pulse_s)
            return self.amplitude_nm * self.levels[i] if i < len(self.levels) else 0.0
        raise AssertionError(self.kind)

    def span_s(self) -> tuple[float, float] | None:
        """``(start, end)`` [s, simulation time] outside which the profile is zero; None when
        it never acts (``none``, zero amplitude, or zero length)."""
        length = {"doublet": 2 * self.pulse_s, "pulse": self.pulse_s,
                  "sine": self.cycles / self.frequency_hz if self.frequency_hz > 0 else 0.0,
                  "piecewise": len(self.levels) * self.pulse_s}.get(self.kind, 0.0)
        if self.amplitude_nm == 0 or length <= 0 or (self.kind == "piecewise" and not any(self.levels)):
            return None
        return self.start_s, self.start_s + length

    def torque_body_nm(self, t: float) -> np.ndarray:
        return self.magnitude(t) * self.axis_body


class ProfileBatch:
    """The torques [N m, body] of B profiles (None: no disturbance) at their times, (B, 3):
    doublets, pulses and none as arrays, the others case by case; each case's value is its
    profile's own :meth:`TorqueProfile.torque_body_nm`."""

    def __init__(self, profiles: list):
        self.profiles, self.B = list(profiles), len(profiles)
        like = np.array([p is not None and p.kind in ("doublet", "pulse", "none") for p in profiles], dtype=bool)
        self.step_like = np.nonzero(like)[0]
        self.others = [b for b, p in enumerate(profiles) if p is not None and not like[b]]
        ps = [profiles[b] for b in self.step_like]
        self.start = np.array([p.start_s for p in ps])
        self.amp = np.array([p.amplitude_nm for p in ps])
        self.pulse = np.array([p.pulse_s for p in ps])
        self.doublet = np.array([p.kind == "doublet" for p in ps], dtype=bool)
        self.none = np.array([p.kind == "none" for p in ps], dtype=bool)
        self.axis = np.array([p.axis_body for p in ps]).reshape(-1, 3)

    def torques(self, t_s) -> np.ndarray:
        """(B, 3) at the times ``t_s`` (B,), or (K, B, 3) at K steps' times (K, B)."""
        t = np.asarray(t_s, dtype=float)
        out = np.zeros(t.shape + (3,))
        for b in self.others:
            tb = t[..., b]
            out[..., b, :] = np.array([self.profiles[b].torque_body_nm(x) for x in np.ravel(tb).tolist()]
                                      ).reshape(tb.shape + (3,))
        if self.step_like.size:
            s = t[..., self.step_like] - self.start
            mag = np.where(s < self.pulse, self.amp, np.where(self.doublet & (s < 2 * self.pulse), -self.amp, 0.0))
            mag = np.where(self.none | (s < 0), 0.0, mag)
            out[..., self.step_like, :] = mag[..., None] * self.axis
        return out


def torques_batch(profiles: list, t_s) -> np.ndarray:
    """The torques of B profiles at their times (:class:`ProfileBatch`, made for one call)."""
    return ProfileBatch(profiles).torques(t_s)


def stamp_parts(t_s: float) -> tuple[int, int]:
    """``(sec, nanosec)`` of a simulation time [s] (t >= 0), in whole nanoseconds as message
    stamps carry it (relative to the mission epoch, see :mod:`.epoch`)."""
    return ros_parts(t_s, 0)


def sample_time_s(sec: int, nanosec: int, dt: float) -> float:
    """When the disturbance for the step that starts at the stamp ``(sec, nanosec)`` is sampled:
    mid-step, ``t + dt / 2``, from the stamp as the disturbance node receives it (so that the
    in-process loop samples at exactly the same float)."""
    return sec + nanosec * 1e-9 + 0.5 * dt
