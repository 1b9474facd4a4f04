"""The sensors of one spacecraft stepped with the truth model's control period (the one place
the sensors node and the in-process loop both take their readings from): per period ``dt``
the gyros' samples (each over its own interval, the body rate linear across the period), the
star trackers' and sun sensors' measurements that fall due (taken at the period's end, the
truth of that instant), and each star tracker measurement's delivery, ``latency_s`` after its
time tag, in the first period that ends at or after it."""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

from ..params import ParameterError, require
from .gyro import GyroParams, GyroTriad
from .star_tracker import Measurement, StarTracker, StarTrackerParams
from .sun_sensor import SunSensor, SunSensorParams


@dataclass
class Readings:
    """What one control period gives the flight software."""

    gyro: list = field(default_factory=list)          # (t_s at the sample's end, (3,) delta angles [rad])
    trackers: list = field(default_factory=list)      # (name, Measurement) delivered now (taken earlier)
    sun: list = field(default_factory=list)           # (name, t_s, SunMeasurement)


def sun_direction_mci(params: Mapping) -> np.ndarray:
    """The unit vector to the Sun in MCI from ``environment.sun_solar_longitude_deg`` (Ls) and
    ``environment.mars_obliquity_deg``: the Sun moves in Mars's orbital plane, tilted by the
    obliquity about MCI X (the vernal equinox, Ls = 0)."""
    ls = math.radians(require(params, "environment.sun_solar_longitude_deg", -360.0, 360.0))
    eps = math.radians(require(params, "environment.mars_obliquity_deg", 0.0, 90.0))
    return np.array([math.cos(ls), math.sin(ls) * math.cos(eps), math.sin(ls) * math.sin(eps)])


def _whole(period_s: float, dt: float, what: str) -> int:
    n = period_s / dt
    if abs(n - round(n)) > 1e-9 or round(n) < 1:
        raise ParameterError(f"{what}: its period {period_s:g} s must be a whole number of control periods "
                             f"of {dt:g} s")
    return int(round(n))


class SensorSuite:
    def __init__(self, params: Mapping, dt: float, mars_radius_m: float, sun_mci):
        self.dt, self.mars_radius_m = float(dt), float(mars_radius_m)
        self.sun_mci = np.asarray(sun_mci, dtype=float) / np.linalg.norm(sun_mci)
        self.gyro = GyroTriad(GyroParams.from_dict(params))
        per = dt * self.gyro.p.sample_rate_hz
        if abs(per - round(per)) > 1e-9 or round(per) < 1:
            raise ParameterError(f"parameter 'gyros.sample_rate_hz' = {self.gyro.p.sample_rate_hz:g}: a whole number "
                                 f"of samples per control period of {dt:g} s is needed")
        self.gyro_per_step = int(round(per))
        names = sorted(params.get("star_trackers", {}))
        self.trackers = [StarTracker(StarTrackerParams.from_dict(params, n), i) for i, n in enumerate(names)]
        self.tracker_every = [_whole(1.0 / t.p.update_rate_hz, dt, f"star tracker {t.p.name}") for t in self.trackers]
        names = sorted(params.get("sun_sensors", {}))
        self.suns = [SunSensor(SunSensorParams.from_dict(params, n), i) for i, n in enumerate(names)]
        self.sun_every = [_whole(1.0 / s.p.update_rate_hz, dt, f"sun sensor {s.p.name}") for s in self.suns]
        self._pending: list[tuple[float, str, Measurement]] = []
        self._taken = [0] * len(self.trackers)
        self._sun_taken = [0] * len(self.suns)

    @classmethod
    def from_node_parameters(cls, p: Mapping) -> "SensorSuite":
        """The suite the sensors node builds from its parameters (``step_s``, ``orbit``, the
        sensors' figures), and the scenario's check with it: one line naming a bad figure."""
        return cls(p, require(p, "step_s", 1e-4, 10.0), require(p, "orbit.mars_radius_m", 1e3, 1e8),
                   sun_direction_mci(p))

    def step(self, k: int, t_end_s: float, omega_start_body, omega_end_body, q_mci_to_body_end,
             r_mci_end_m) -> Readings:
        """The readings of control period ``k`` (ending at ``t_end_s``), from the body rates at
        its two ends and the attitude and position at its end."""
        out = Readings()
        w0, w1 = np.asarray(omega_start_body, dtype=float), np.asarray(omega_end_body, dtype=float)
        n = self.gyro_per_step
        for i in range(n):
            a, b = w0 + (w1 - w0) * (i / n), w0 + (w1 - w0) * ((i + 1) / n)
            out.gyro.append((t_end_s - (n - 1 - i) * self.gyro.dt, self.gyro.sample(a, b)))
        for j, (st, every) in enumerate(zip(self.trackers, self.tracker_every)):
            if (k + 1) % every == 0:
                m = st.measure(self._taken[j], t_end_s, q_mci_to_body_end, r_mci_end_m, self.sun_mci,
                               self.mars_radius_m)
                self._taken[j] += 1
                self._pending.append((t_end_s + st.p.latency_s, st.p.name, m))
        due = [x for x in self._pending if x[0] <= t_end_s + 1e-9]
        self._pending = [x for x in self._pending if x[0] > t_end_s + 1e-9]
        out.trackers = [(name, m) for _, name, m in due]
        for j, (ss, every) in enumerate(zip(self.suns, self.sun_every)):
            if (k + 1) % every == 0:
                out.sun.append((ss.p.name, t_end_s, ss.measure(self._sun_taken[j], q_mci_to_body_end, r_mci_end_m,
                                                               self.sun_mci, self.mars_radius_m)))
                self._sun_taken[j] += 1
        return out

    @staticmethod
    def delivery_step(t_tag_s: float, latency_s: float, dt: float) -> int:
        """The index of the control period in which a measurement tagged ``t_tag_s`` arrives."""
        return int(math.ceil((t_tag_s + latency_s) / dt - 1e-9)) - 1
