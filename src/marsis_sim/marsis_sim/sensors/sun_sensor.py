"""A coarse sun sensor: the direction to the Sun in body axes, with a white angular noise,
inside its field of view (a cone about its boresight), and nothing outside it or in the
shadow of Mars (a cylinder of the planet's radius behind it: the Sun's own angular size and
the penumbra are neglected). Draws come from ``(seed, sensor, sample)`` alone."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Mapping

import numpy as np

from ..params import require
from ..physics.frames import dcm
from .common import Draws, normals, unit_vector


@dataclass(frozen=True)
class SunSensorParams:
    name: str
    boresight_body: np.ndarray          # unit, body axes
    half_field_of_view_rad: float
    noise_rad: float                    # 1 sigma about each of the two axes normal to the Sun line
    update_rate_hz: float
    seed: int

    @classmethod
    def from_dict(cls, p: Mapping, name: str, prefix: str = "sun_sensors") -> "SunSensorParams":
        f = f"{prefix}.{name}"
        b = unit_vector(p, f"{f}.boresight_body")
        return cls(name, b, math.radians(require(p, f"{f}.half_field_of_view_deg", 1.0, 90.0)),
                   require(p, f"{f}.noise_rad", 0.0, 0.2), require(p, f"{f}.update_rate_hz", 0.01, 100.0),
                   require(p, f"{f}.seed", 0, 2**31 - 1, kind=int))


@dataclass(frozen=True)
class SunMeasurement:
    sun_body: np.ndarray | None         # unit vector, body axes (None when not valid)
    valid: bool
    why: str                            # "" when valid: "field_of_view" or "eclipse"


class SunSensor:
    def __init__(self, p: SunSensorParams, index: int = 0):
        self.p, self.index = p, index
        self.draws = Draws((p.seed, index), 13, 2)

    def measure(self, k: int, q_mci_to_body, r_mci_m, sun_mci, mars_radius_m: float) -> SunMeasurement:
        """Sample ``k``: the body's attitude and position, the unit vector to the Sun (MCI)."""
        s_mci = np.asarray(sun_mci, dtype=float)
        r = np.asarray(r_mci_m, dtype=float)
        along = float(r @ s_mci)
        if along < 0 and float(np.linalg.norm(r - along * s_mci)) < mars_radius_m:
            return SunMeasurement(None, False, "eclipse")
        s = dcm(np.asarray(q_mci_to_body, dtype=float)).T @ s_mci          # the Sun line in body axes
        if float(s @ self.p.boresight_body) < math.cos(self.p.half_field_of_view_rad):
            return SunMeasurement(None, False, "field_of_view")
        u, v = normals(s)
        e = self.p.noise_rad * self.draws.row(k)
        m = s + e[0] * u + e[1] * v
        return SunMeasurement(m / np.linalg.norm(m), True, "")
