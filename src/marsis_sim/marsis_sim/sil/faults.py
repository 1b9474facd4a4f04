"""Faults injected between the flight software and the plant, reproducible from a seed (no ROS).

A scenario's ``faults:`` mapping (all keys optional):

    seed: 1                                  # every random draw comes from (seed, step)
    command_delay_steps: 0                   # the plant gets at step k the command for step k - N
    command_drop: {probability: 0.0, steps: []}          # dropped: the plant sees no command
    command_corrupt: {steps: [], value: nan, wheel: 0}   # value: nan | inf | out_of_range
    sensor:                                  # what the controller sees; the truth is recorded beside
      attitude_noise_rad: 0.0                # white, per axis, small rotation of q_lvlh_to_body
      attitude_bias_rad: [0, 0, 0]
      rate_noise_rad_s: 0.0                  # white, per axis, on both body rates
      rate_bias_rad_s: [0, 0, 0]
    wheel_failure: {wheel: pitch, from_s: 30.0, kind: stuck}   # in the plant (stuck | no_torque)

The plant and the flight software are unchanged: the fault node sits on their topics.
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from ..params import ParameterError, check_number

FAULT_KEYS = ("seed", "command_delay_steps", "command_drop", "command_corrupt", "sensor", "wheel_failure")
CORRUPT_VALUES = {"nan": float("nan"), "inf": float("inf"), "out_of_range": 1.0e6}
OUT_OF_RANGE_NM = CORRUPT_VALUES["out_of_range"]


def _num(d: Mapping, key: str, where: str, lo: float, hi: float, default: float, kind=float):
    return check_number(d.get(key, default), f"faults.{where}{key}", lo, hi, kind)


def _vec3(d: Mapping, key: str, where: str) -> np.ndarray:
    v = d.get(key, [0.0, 0.0, 0.0])
    if not isinstance(v, (list, tuple)) or len(v) != 3 or not all(
            isinstance(x, (int, float)) and not isinstance(x, bool) and abs(x) <= 1.0 for x in v):
        raise ParameterError(f"faults.{where}{key} = {v!r}: allowed three numbers in [-1, 1]")
    return np.array(v, dtype=float)


def _keys(d, allowed, where):
    if not isinstance(d, Mapping):
        raise ParameterError(f"faults{where}: must be a mapping")
    for k in d:
        if k not in allowed:
            raise ParameterError(f"faults{where}: unknown key '{k}': known: {', '.join(allowed)}")


@dataclass(frozen=True)
class FaultPlan:
    seed: int = 0
    delay_steps: int = 0
    drop_probability: float = 0.0
    drop_steps: frozenset = frozenset()
    corrupt_steps: frozenset = frozenset()
    corrupt_value: str = "nan"
    corrupt_wheel: int = 0
    attitude_noise_rad: float = 0.0
    attitude_bias_rad: np.ndarray = field(default_factory=lambda: np.zeros(3))
    rate_noise_rad_s: float = 0.0
    rate_bias_rad_s: np.ndarray = field(default_factory=lambda: np.zeros(3))

    @classmethod
    def from_dict(cls, f: Mapping | None) -> "FaultPlan":
        """The plan of a ``faults:`` mapping (``wheel_failure`` goes to the plant)."""
        f = f or {}
        _keys(f, FAULT_KEYS, "")
        drop = f.get("command_drop") or {}
        _keys(drop, ("probability", "steps"), ".command_drop")
        cor = f.get("command_corrupt") or {}
        _keys(cor, ("steps", "value", "wheel"), ".command_corrupt")
        sen = f.get("sensor") or {}
        _keys(sen, ("attitude_noise_rad", "attitude_bias_rad", "rate_noise_rad_s", "rate_bias_rad_s"), ".sensor")
        value = cor.get("value", "nan")
        if value not in CORRUPT_VALUES:
            raise ParameterError(f"faults.command_corrupt.value = {value!r}: allowed {', '.join(CORRUPT_VALUES)}")
        steps = lambda d, w: frozenset(_steps(d.get("steps", []), w))  # noqa: E731
        return cls(_num(f, "seed", "", 0, 2**32 - 1, 0, int), _num(f, "command_delay_steps", "", 0, 100000, 0, int),
                   _num(drop, "probability", "command_drop.", 0.0, 1.0, 0.0), steps(drop, "command_drop"),
                   steps(cor, "command_corrupt"), value, _num(cor, "wheel", "command_corrupt.", 0, 63, 0, int),
                   _num(sen, "attitude_noise_rad", "sensor.", 0.0, 1.0, 0.0), _vec3(sen, "attitude_bias_rad", "sensor."),
                   _num(sen, "rate_noise_rad_s", "sensor.", 0.0, 1.0, 0.0), _vec3(sen, "rate_bias_rad_s", "sensor."))

    @property
    def sensor_active(self) -> bool:
        return bool(self.attitude_noise_rad or self.rate_noise_rad_s or self.attitude_bias_rad.any()
                    or self.rate_bias_rad_s.any())

    def rng(self, k: int, stream: int) -> np.random.Generator:
        """The draws of step k for one purpose: the same whatever the message timing."""
        return np.random.default_rng([self.seed, k, stream])

    def dropped(self, k: int) -> bool:
        return k in self.drop_steps or (self.drop_probability > 0 and
                                        self.rng(k, 1).random() < self.drop_probability)

    def command_for(self, k: int, history: Mapping[int, list]) -> tuple[list | None, str]:
        """What the plant receives at step k: torques (None: no command) and the fault applied
        ('' none, 'delay', 'drop', 'corrupt'). ``history``: the controller's commands by step."""
        src = k - self.delay_steps
        u = history.get(src) if src >= 0 else None
        if self.dropped(k):
            return None, "drop"
        if u is None:
            return None, "delay" if self.delay_steps else "missing"
        u = list(u)
        if k in self.corrupt_steps:
            if self.corrupt_wheel >= len(u):
                raise ParameterError(f"faults.command_corrupt.wheel = {self.corrupt_wheel}: allowed 0..{len(u) - 1}")
            u[self.corrupt_wheel] = CORRUPT_VALUES[self.corrupt_value]
            return u, "corrupt"
        return u, "delay" if self.delay_steps else ""

    def sensed(self, k: int, q_lvlh_to_body: np.ndarray, omega_rad_s: np.ndarray):
        """(q, delta omega) the controller sees at step k: q rotated by bias + noise (a small
        rotation vector in body axes), and the rate error to add to both body rates."""
        from ..physics.frames import axis_angle, qmul
        rv = self.attitude_bias_rad + self.attitude_noise_rad * self.rng(k, 2).standard_normal(3)
        ang = float(np.linalg.norm(rv))
        q = q_lvlh_to_body if ang == 0 else qmul(q_lvlh_to_body, axis_angle(rv / ang, ang))
        dw = self.rate_bias_rad_s + self.rate_noise_rad_s * self.rng(k, 3).standard_normal(3)
        return q, dw


def _steps(v, where) -> list[int]:
    if not isinstance(v, (list, tuple)) or not all(isinstance(x, int) and not isinstance(x, bool) and x >= 0
                                                   for x in v):
        raise ParameterError(f"faults.{where}.steps = {v!r}: allowed a list of step indices >= 0")
    return list(v)
