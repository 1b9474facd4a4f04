"""A reaction wheel that fails from a given time (fault injection).

``no_torque``: the motor produces nothing (a dead drive): the wheel coasts at its speed and
neither control nor a disturbance routed through it reaches the bus. ``stuck``: the bearing
seizes: a friction torque, unbounded, takes the wheel's speed relative to the bus to zero
within each step (``-h_rel / dt``); being internal, it moves the wheel's momentum to the bus
and conserves the total. ``friction``: a bearing that degrades: a friction torque against the
wheel's spin relative to the bus, growing from zero at ``from_s`` at ``growth_nm_per_s``; over a
step it never does more than stop the wheel (at most ``|h_rel| / dt``). The motor torque is
applied beside it, so the friction is what the tachometer shows against the command.
"""
from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from ..params import ParameterError, require

KINDS = ("stuck", "no_torque", "friction")
KEYS = ("wheel", "from_s", "kind", "growth_nm_per_s")
#: the kinds' codes in the compiled plant step (plant_step.h)
KIND_CODES = {"no_torque": 0.0, "stuck": 1.0, "friction": 2.0}


@dataclass(frozen=True)
class WheelFailure:
    wheel: int                  # index in the plant's wheel order
    name: str
    from_s: float               # simulation time it fails at [s]
    kind: str
    growth_nm_per_s: float = 0.0    # friction: how fast the friction torque grows [N m / s]

    @classmethod
    def from_dict(cls, params: Mapping, wheel_names) -> "WheelFailure | None":
        """``plant.wheel_failure: {wheel: NAME, from_s: T, kind: stuck|no_torque|friction,
        growth_nm_per_s: G (friction only)}``, or None."""
        f = params.get("plant", {}).get("wheel_failure") if isinstance(params.get("plant"), Mapping) else None
        if not f:
            return None
        if not isinstance(f, Mapping) or set(f) - set(KEYS):
            raise ParameterError(f"parameter 'plant.wheel_failure' = {dict(f) if isinstance(f, Mapping) else f!r}: "
                                 f"allowed a mapping of {', '.join(KEYS)}")
        name = require(params, "plant.wheel_failure.wheel", kind=str)
        if name not in wheel_names:
            raise ParameterError(f"parameter 'plant.wheel_failure.wheel' = {name!r}: allowed {list(wheel_names)}")
        kind = require(params, "plant.wheel_failure.kind", kind=str)
        if kind not in KINDS:
            raise ParameterError(f"parameter 'plant.wheel_failure.kind' = {kind!r}: allowed {KINDS}")
        growth = 0.0
        if kind == "friction" or "growth_nm_per_s" in f:   # (with another kind unused: a campaign may
            growth = require(params, "plant.wheel_failure.growth_nm_per_s", 1e-9, 100.0)  # disperse both)
        return cls(list(wheel_names).index(name), name,
                   require(params, "plant.wheel_failure.from_s", -1e7, 1e7), kind, growth)

    def active(self, t_s: float) -> bool:
        return t_s >= self.from_s - 1e-9

    def torques(self, applied_nm: np.ndarray, h_rel_nms: np.ndarray, dt: float, t_s: float) -> np.ndarray:
        """The torques on the wheels' spin over the next step from ``t_s`` [N m] (motor and
        bearing; the arithmetic of plant_step.h's ``wheels_one``)."""
        u = np.array(applied_nm, dtype=float)
        h = float(h_rel_nms[self.wheel])
        if self.kind == "no_torque":
            u[self.wheel] = 0.0
        elif self.kind == "stuck":
            u[self.wheel] = -h / dt
        else:
            el = t_s - self.from_s
            el = el if el > 0.0 else 0.0
            f = self.growth_nm_per_s * el
            lim = abs(h) / dt
            u[self.wheel] = u[self.wheel] - math.copysign(lim if lim < f else f, h)
        return u
