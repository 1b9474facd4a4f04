"""Solar radiation pressure torque (optional; ``plant.solar_pressure.enabled``, off by default).

A sun-facing surface of area ``area_m2`` and reflectivity ``reflectivity`` (0 absorbing, 1
mirror) whose centre of pressure sits at ``cp_offset_body_m`` from the vehicle's centre of mass
feels ``F = -P (1 + reflectivity) A s`` (``s`` the unit vector to the sun, body axes) and the
torque ``cp x F``. ``P = 4.56e-6 N/m^2 (1 AU / d)^2`` with ``d = sun_distance_au`` (Mars: 1.38
to 1.67 AU). The sun direction is fixed in MCI over a run (it turns 0.5 deg a day seen from
Mars); eclipses are not modelled.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import numpy as np

from ..params import ParameterError, require, require_vector
from .frames import dcm

P_1AU_N_M2 = 4.56e-6          # solar radiation pressure on an absorbing surface at 1 AU


@dataclass(frozen=True)
class SolarPressure:
    area_m2: float
    reflectivity: float
    cp_offset_body_m: np.ndarray
    sun_direction_mci: np.ndarray
    sun_distance_au: float

    @classmethod
    def from_dict(cls, p: Mapping) -> "SolarPressure | None":
        """``None`` when disabled (the default)."""
        b = "plant.solar_pressure"
        if not require(p, f"{b}.enabled", kind=bool, default=False):
            return None
        s = require_vector(p, f"{b}.sun_direction_mci", 3, -1.0, 1.0)
        if abs(np.linalg.norm(s) - 1.0) > 1e-9:
            raise ParameterError(f"parameter '{b}.sun_direction_mci' must be a unit vector, got {s}")
        return cls(require(p, f"{b}.area_m2", 0.0, 1e3), require(p, f"{b}.reflectivity", 0.0, 1.0),
                   require_vector(p, f"{b}.cp_offset_body_m", 3, -100.0, 100.0), s,
                   require(p, f"{b}.sun_distance_au", 0.1, 50.0))

    @property
    def pressure_n_m2(self) -> float:
        return P_1AU_N_M2 / self.sun_distance_au**2

    def torque_body_nm(self, q_mci_to_body: np.ndarray) -> np.ndarray:
        s = dcm(q_mci_to_body).T @ self.sun_direction_mci
        F = -self.pressure_n_m2 * (1.0 + self.reflectivity) * self.area_m2 * s
        return np.cross(self.cp_offset_body_m, F)
