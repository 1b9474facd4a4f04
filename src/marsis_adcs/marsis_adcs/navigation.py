"""The flight software's attitude determination: what it knows of its attitude from its own
sensors (``sensors: flown``), never the truth.

Its inputs are those of the flight software's sensor topics: the gyros' samples (a mean rate
over each sample interval, ``sensor_msgs/Imu``), the star trackers' measurements with their
time tags (``marsis_msgs/StarTrackerMeasurement``) and the navigation solution's LVLH frame
(``OrbitState.q_mci_to_lvlh``: the on-board orbit ephemeris). It runs the gyro-stellar MEKF
(:mod:`.estimation`) from the first valid star tracker measurement on, and gives the control
law the LVLH attitude and the body rate it estimates.

Its knowledge of the sensors is the datasheet and the mounting drawing: the nominal figures
and mountings of ``ros_ws/config/sensors.yaml`` (the gyros' axes, their angle and rate random
walks, each tracker's boresight and roll and its noise), never the errors the simulator draws
(biases, misalignments, scale factors). The tuning of the filter itself is ``adcs.yaml``'s
``estimation`` section. It imports nothing of the simulator.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Mapping

import numpy as np

from .attitude import quat_product
from .config import ConfigError, number, vector
from .estimation import EstimatorParams, GyroStellarMEKF, _conj, _dcm


def _normals(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The mounting drawing's convention: two unit vectors normal to the boresight ``a`` (the
    cross product with the body axis least aligned with it, then the third)."""
    ref = np.eye(3)[int(np.argmin(np.abs(a)))]
    u = np.cross(a, ref)
    u /= np.linalg.norm(u)
    return u, np.cross(a, u)


def _from_dcm(R: np.ndarray) -> np.ndarray:
    """The scalar-last quaternion of a rotation matrix (Shepperd's method)."""
    t = np.trace(R)
    cands = [t, R[0, 0], R[1, 1], R[2, 2]]
    i = int(np.argmax(cands))
    if i == 0:
        w = 0.5 * math.sqrt(1 + t)
        q = [(R[2, 1] - R[1, 2]) / (4 * w), (R[0, 2] - R[2, 0]) / (4 * w), (R[1, 0] - R[0, 1]) / (4 * w), w]
    elif i == 1:
        x = 0.5 * math.sqrt(1 + 2 * R[0, 0] - t)
        q = [x, (R[0, 1] + R[1, 0]) / (4 * x), (R[0, 2] + R[2, 0]) / (4 * x), (R[2, 1] - R[1, 2]) / (4 * x)]
    elif i == 2:
        y = 0.5 * math.sqrt(1 + 2 * R[1, 1] - t)
        q = [(R[0, 1] + R[1, 0]) / (4 * y), y, (R[1, 2] + R[2, 1]) / (4 * y), (R[0, 2] - R[2, 0]) / (4 * y)]
    else:
        z = 0.5 * math.sqrt(1 + 2 * R[2, 2] - t)
        q = [(R[0, 2] + R[2, 0]) / (4 * z), (R[1, 2] + R[2, 1]) / (4 * z), z, (R[1, 0] - R[0, 1]) / (4 * z)]
    q = np.array(q)
    return -q if q[3] < 0 else q


def tracker_mounting(boresight_body, roll_rad: float) -> np.ndarray:
    """``q_body_to_tracker`` of a tracker's drawing: its z the boresight, its x turned by
    ``roll_rad`` about it from the first normal."""
    z = np.asarray(boresight_body, dtype=float)
    z = z / np.linalg.norm(z)
    u, v = _normals(z)
    x = math.cos(roll_rad) * u + math.sin(roll_rad) * v
    return _from_dcm(np.column_stack([x, np.cross(z, x), z]))


@dataclass(frozen=True)
class NavigationParams:
    filter: EstimatorParams
    gyro_sample_s: float

    @classmethod
    def from_dict(cls, p: Mapping) -> "NavigationParams":
        """From the ADCS's parameters: ``sensors`` (the sensors' datasheet, sensors.yaml's
        nominal figures) and ``estimation`` (the filter's tuning)."""
        s = p.get("sensors")
        if not isinstance(s, Mapping):
            raise ConfigError("parameter 'sensors': the sensors' datasheet (ros_ws/config/sensors.yaml) is needed "
                              "for sensors: flown")
        axes = vector(p, "sensors.gyros.axes_body", 9).reshape(3, 3)
        if abs(abs(np.linalg.det(axes)) - 1.0) > 1e-6:
            raise ConfigError("parameter 'sensors.gyros.axes_body': the three gyros' axes must be unit and independent")
        rate = number(p, "sensors.gyros.sample_rate_hz", 0.1, 10000.0)
        trackers = {}
        for name in sorted(s.get("star_trackers", {})):
            f = f"sensors.star_trackers.{name}"
            bore = vector(p, f"{f}.boresight_body", 3)
            q = tracker_mounting(bore, math.radians(number(p, f"{f}.roll_deg", -360.0, 360.0)))
            cross = number(p, f"{f}.noise_cross_boresight_rad", 0.0, 0.1)
            about = number(p, f"{f}.noise_about_boresight_rad", 0.0, 0.1)
            trackers[name] = (q, np.array([cross, cross, about]))
        if not trackers:
            raise ConfigError("parameter 'sensors.star_trackers': at least one star tracker")
        e = "estimation"
        # the filter's bias is a random walk: its diffusion the datasheet's rate random walk and
        # the bias instability's drive (a Gauss-Markov bias of spread s and time T: 2 s^2 / T)
        rrw = number(p, "sensors.gyros.rate_random_walk_rad_s_sqrt_s", 0.0, 1.0)
        bi = number(p, "sensors.gyros.bias_instability_rad_s", 0.0, 1.0)
        tc = number(p, "sensors.gyros.bias_correlation_s", 1e-3, 1e9)
        fp = EstimatorParams(axes, 1.0 / rate,
                             number(p, "sensors.gyros.angle_random_walk_rad_sqrt_s", 0.0, 1.0),
                             math.sqrt(rrw * rrw + 2.0 * bi * bi / tc),
                             trackers, number(p, f"{e}.initial_sigma_rad", 1e-9, 1.0),
                             number(p, f"{e}.initial_bias_sigma_rad_s", 1e-12, 1.0),
                             number(p, f"{e}.history_s", 0.1, 600.0))
        return cls(fp, 1.0 / rate)


def attitude_sigma(covariance) -> float:
    """An estimate's largest 1-sigma attitude error [rad]: the square root of the largest
    eigenvalue of its attitude block (the node's and the in-process loop's alike)."""
    P = np.asarray(covariance, dtype=float).reshape(6, 6)[:3, :3]
    return float(np.sqrt(max(np.linalg.eigvalsh(0.5 * (P + P.T)).max(), 0.0)))


@dataclass
class Estimate:
    """What the flight software believes at one step (None fields: not yet determined)."""
    valid: bool
    q_mci_to_body_est: np.ndarray | None = None
    q_lvlh_to_body_est: np.ndarray | None = None
    omega_body_mci_rad_s_est: np.ndarray | None = None
    gyro_bias_rad_s_est: np.ndarray | None = None
    covariance: np.ndarray | None = None
    nis: float = float("nan")


class AttitudeDetermination:
    """The MEKF, started at the first valid star tracker measurement and fed every gyro sample
    and measurement after it. Gyro samples before it are kept (up to the filter's history) so
    that the filter starts at the measurement's own time and catches up."""

    def __init__(self, p: NavigationParams):
        self.p = p
        self.f: GyroStellarMEKF | None = None
        self.early: list[tuple[float, np.ndarray]] = []      # (t at the end, delta angles) before the start
        self.last_rate: np.ndarray | None = None
        self.Ginv = np.linalg.inv(np.asarray(p.filter.gyro_axes_body, dtype=float))   # gyro axes to body

    def raw_rate_body(self) -> np.ndarray | None:
        """The last gyro sample's rate in body axes [rad/s], no bias removed: what safe mode
        reads before any star tracker solution (None before the first sample)."""
        return None if self.last_rate is None else self.Ginv @ self.last_rate

    def step(self, gyro: list, trackers: list, q_mci_to_lvlh) -> Estimate:
        """One control period: ``gyro`` its samples ``(t_end_s, mean rate (3,) [rad/s] in the
        gyros' axes)``, in time order; ``trackers`` the measurements delivered in it
        ``(name, t_tag_s, valid, q_mci_to_tracker)``; ``q_mci_to_lvlh`` the navigation
        solution's LVLH at the period's end."""
        dt = self.p.gyro_sample_s
        nis = float("nan")
        for t, w in gyro:
            dth = np.asarray(w, dtype=float) * dt
            self.last_rate = np.asarray(w, dtype=float)
            if self.f is None:
                self.early.append((float(t), dth))
                keep = int(round(self.p.filter.history_s / dt))
                del self.early[:-keep]
            else:
                self.f.gyro(dth)
        for name, t_tag, valid, q in trackers:
            if not valid or name not in self.p.filter.trackers:
                continue
            if self.f is None:
                self._start(name, float(t_tag), q)
            else:
                r = self.f.star_tracker(name, float(t_tag), q)
                nis = float("nan") if r is None else r
        if self.f is None or self.last_rate is None:
            return Estimate(False)
        q_mb = self.f.q_mci_to_body
        q_lb = np.array(quat_product(_conj(q_mci_to_lvlh), q_mb))
        if q_lb[3] < 0:
            q_lb = -q_lb
        w = self.f.Ginv @ self.last_rate - self.f.bias_rad_s
        return Estimate(True, q_mb.copy(), q_lb, w, self.f.bias_rad_s.copy(), self.f.covariance.copy(), nis)

    def _start(self, name: str, t_tag: float, q_mci_to_st) -> None:
        """The filter starts at the tracker's attitude at its time tag (``q_mci_to_body =
        q_mci_to_st * conj(q_body_to_st)``), with that solution's covariance (the tracker's
        noise, in body axes), and propagates the gyro samples taken since."""
        q_bs, sig = self.p.filter.trackers[name]
        q0 = np.array(quat_product(np.asarray(q_mci_to_st, dtype=float), _conj(q_bs)))
        C = _dcm(q_bs)                                   # tracker axes to body axes
        self.f = GyroStellarMEKF(self.p.filter, t_tag, q0,
                                 attitude_covariance0=C @ np.diag(np.asarray(sig) ** 2) @ C.T)
        for t, dth in self.early:
            if t > t_tag + 1e-9:
                self.f.gyro(dth)
        self.early = []
