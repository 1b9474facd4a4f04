"""A reaction wheel that fails from a given time (fault injection, issue #9).

``no_torque``: the motor produces nothing (a dead drive): the wheel coasts at its speed and
neither control nor a disturbance routed through it reaches the bus. ``stuck``: the bearing
seizes: a friction torque, unbounded, takes the wheel's speed relative to the bus to zero
within each step (``-h_rel / dt``); being internal, it moves the wheel's momentum to the bus
and conserves the total.
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from ..params import ParameterError, require

KINDS = ("stuck", "no_torque")
KEYS = ("wheel", "from_s", "kind")


@dataclass(frozen=True)
class WheelFailure:
    wheel: int                  # index in the plant's wheel order
    name: str
    from_s: float               # simulation time it fails at [s]
    kind: str

    @classmethod
    def from_dict(cls, params: Mapping, wheel_names) -> "WheelFailure | None":
        """``plant.wheel_failure: {wheel: NAME, from_s: T, kind: stuck|no_torque}``, or None."""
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
        return cls(list(wheel_names).index(name), name,
                   require(params, "plant.wheel_failure.from_s", -1e7, 1e7), kind)

    def active(self, t_s: float) -> bool:
        return t_s >= self.from_s - 1e-9

    def torques(self, applied_nm: np.ndarray, h_rel_nms: np.ndarray, dt: float) -> np.ndarray:
        """The motor torques the wheels really apply over the next step [N m]."""
        u = np.array(applied_nm, dtype=float)
        u[self.wheel] = 0.0 if self.kind == "no_torque" else -float(h_rel_nms[self.wheel]) / dt
        return u
