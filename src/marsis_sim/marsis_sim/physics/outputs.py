"""The plant's output types (no ROS imports): what one step publishes, and what the wheel
limits did to its command. They live below the array arithmetic that fills them
(:mod:`.batch`) and the models that return them (:mod:`.plant_model`, :mod:`.spacecraft`), so
that each of those imports only downward."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .orbit import OrbitSample


@dataclass
class WheelLimitReport:
    """What the plant's wheel limits did to one step's motor torque request."""

    applied_nm: np.ndarray
    torque_saturated: np.ndarray
    momentum_saturated: np.ndarray



@dataclass
class PlantOutputs:
    """Everything the plant publishes for one step (SI units, frames in the names). The arrays
    may be read-only views of the plant's state: copy before changing them."""

    t_s: float
    orbit: OrbitSample
    q_mci_to_body: np.ndarray
    q_lvlh_to_body: np.ndarray
    omega_body_mci_rad_s: np.ndarray
    omega_body_lvlh_rad_s: np.ndarray
    euler_rad: tuple[float, float, float]          # (roll, pitch, yaw), Z-X-Y sequence
    wheel_speed_rad_s: np.ndarray
    wheel_momentum_nms: np.ndarray                 # relative spin momentum
    wheel_applied_torque_nm: np.ndarray
    wheel_torque_saturated: np.ndarray
    wheel_momentum_saturated: np.ndarray
    wheel_momentum_body_nms: np.ndarray
    boom_names: tuple[str, ...] = ()
    boom_tip_deflection_body_m: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    modal_coordinates: np.ndarray = field(default_factory=lambda: np.zeros(0))
    modal_rates: np.ndarray = field(default_factory=lambda: np.zeros(0))
    wheel_axes_body: np.ndarray = field(default_factory=lambda: np.zeros((3, 0)))   # 3 x N, as WheelState
