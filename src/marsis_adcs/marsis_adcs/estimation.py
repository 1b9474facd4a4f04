"""On-board attitude estimation: a gyro-stellar multiplicative extended Kalman filter
(Lefferts, Markley and Shuster 1982; Markley and Crassidis 2014, ch. 7), the flight
software's own (it imports nothing of the simulator).

State: the attitude ``q_mci_to_body`` (scalar last) and the gyros' bias ``b`` [rad/s, body].
Error state: ``[dtheta, db]`` (6), ``q_true = q_est * dq(dtheta)``, covariance ``P``.

* Propagation on each gyro sample (delta angles ``dtheta_g`` over ``dt``): the body's turn
  ``dphi = G^-1 dtheta_g - b dt`` (``G`` the gyros' nominal axes), ``q <- q * dq(dphi)``,
  ``P <- Phi P Phi^T + Q`` with Farrenkopf's discrete noise of an angle random walk
  ``sigma_v`` and a rate random walk ``sigma_u``.
* Update with a star tracker's ``q_mci_to_st`` taken at ``t`` (its time tag): the state of
  the gyro sample at ``t`` is updated, then the samples since are propagated again (the
  measurement's latency costs nothing). Residual ``z = 2 vec(conj(q_est * q_body_to_st) *
  q_meas)`` (tracker axes), ``H = [C_bs^T, 0]``, Joseph's form; ``nis`` holds each update's
  normalised innovation squared.
Between star tracker measurements (an outage, an exclusion) the filter propagates on the
gyros alone and its covariance grows.
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np

from .attitude import quat_product


def _dq(v) -> np.ndarray:
    """The unit quaternion of the rotation vector ``v`` [rad]."""
    a = math.sqrt(float(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]))
    if a < 1e-12:
        return np.array([0.5 * v[0], 0.5 * v[1], 0.5 * v[2], 1.0])
    s = math.sin(0.5 * a) / a
    return np.array([v[0] * s, v[1] * s, v[2] * s, math.cos(0.5 * a)])


def _mul(p, q) -> np.ndarray:
    """Hamilton product ``p * q`` (scalar last), as an array."""
    return np.array(quat_product(p, q))


def _conj(q) -> np.ndarray:
    return np.array([-q[0], -q[1], -q[2], q[3]])


def _dcm(q) -> np.ndarray:
    """The matrix of ``q_a_to_b``: b-coordinates to a-coordinates."""
    x, y, z, w = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


@dataclass(frozen=True)
class EstimatorParams:
    """The filter's tuning and the sensors' nominal geometry (SI)."""

    gyro_axes_body: np.ndarray          # 3 x 3, rows the gyros' nominal axes
    gyro_period_s: float
    sigma_v_rad_sqrt_s: float           # gyro angle random walk
    sigma_u_rad_s_sqrt_s: float         # gyro rate random walk (and the bias instability's drive)
    trackers: dict                      # name -> (q_body_to_st (4,), sigma per tracker axis (3,))
    initial_sigma_rad: float            # attitude, per axis
    initial_bias_sigma_rad_s: float
    history_s: float = 5.0              # how far back a time-tagged measurement may reach


@dataclass
class _Sample:
    t_s: float
    q: np.ndarray
    b: np.ndarray
    P: np.ndarray
    dtheta: np.ndarray                  # the gyro sample that led to this state (None at the start)


class GyroStellarMEKF:
    def __init__(self, p: EstimatorParams, t0_s: float, q0_mci_to_body, b0_rad_s=(0.0, 0.0, 0.0),
                 attitude_covariance0=None):
        """``attitude_covariance0``: the initial attitude's covariance (3 x 3, body axes, rad^2),
        when it is known better than ``initial_sigma_rad`` says (a star tracker's solution)."""
        self.p = p
        self.Ginv = np.linalg.inv(np.asarray(p.gyro_axes_body, dtype=float))
        P0 = np.diag([p.initial_sigma_rad ** 2] * 3 + [p.initial_bias_sigma_rad_s ** 2] * 3)
        if attitude_covariance0 is not None:
            P0[:3, :3] = np.asarray(attitude_covariance0, dtype=float)
        self.hist: deque[_Sample] = deque(maxlen=max(2, int(round(p.history_s / p.gyro_period_s)) + 2))
        q0 = np.asarray(q0_mci_to_body, dtype=float)
        self.hist.append(_Sample(float(t0_s), q0 / np.linalg.norm(q0), np.array(b0_rad_s, dtype=float), P0, None))
        self.nis: list[float] = []
        dt, sv, su = p.gyro_period_s, p.sigma_v_rad_sqrt_s, p.sigma_u_rad_s_sqrt_s
        I3 = np.eye(3)
        self.Q = np.block([[(sv * sv * dt + su * su * dt ** 3 / 3) * I3, (-0.5 * su * su * dt * dt) * I3],
                           [(-0.5 * su * su * dt * dt) * I3, (su * su * dt) * I3]])
        self._Phi = np.eye(6)                       # the transition's constant part (its bias block)
        self._Phi[:3, 3:] = -dt * I3
        # each tracker's measurement matrix and noise (its mounting is fixed)
        self._HR = {}
        for name, (q_bs, sig) in p.trackers.items():
            H = np.zeros((3, 6))
            H[:, :3] = _dcm(q_bs).T
            self._HR[name] = (H, np.diag(np.asarray(sig, dtype=float) ** 2))

    # ---- the state now ----
    @property
    def t_s(self) -> float:
        return self.hist[-1].t_s

    @property
    def q_mci_to_body(self) -> np.ndarray:
        return self.hist[-1].q

    @property
    def bias_rad_s(self) -> np.ndarray:
        return self.hist[-1].b

    @property
    def covariance(self) -> np.ndarray:
        return self.hist[-1].P

    def rate_body_rad_s(self, dtheta) -> np.ndarray:
        """The body rate a gyro sample gives, bias removed [rad/s]."""
        return self.Ginv @ np.asarray(dtheta, dtype=float) / self.p.gyro_period_s - self.hist[-1].b

    # ---- propagation ----
    def _propagate(self, s: _Sample, dtheta) -> _Sample:
        dt = self.p.gyro_period_s
        dphi = self.Ginv @ np.asarray(dtheta, dtype=float) - s.b * dt
        dq = _dq(dphi)
        q = _mul(s.q, dq)
        q /= np.linalg.norm(q)
        Phi = self._Phi.copy()
        Phi[:3, :3] = _dcm(dq).T                            # the error carried into the new body axes
        P = Phi @ s.P @ Phi.T + self.Q
        return _Sample(s.t_s + dt, q, s.b.copy(), 0.5 * (P + P.T), np.asarray(dtheta, dtype=float))

    def gyro(self, dtheta) -> None:
        """One gyro sample (its delta angles [rad] over the sample period that ends now)."""
        self.hist.append(self._propagate(self.hist[-1], dtheta))

    # ---- update ----
    def star_tracker(self, name: str, t_s: float, q_mci_to_st) -> float | None:
        """A tracker's measurement taken at ``t_s``: the state then updated, the samples since
        propagated again. Returns its NIS (None if it is older than the history or in the
        future)."""
        i = next((j for j in range(len(self.hist) - 1, -1, -1) if abs(self.hist[j].t_s - t_s) <= 1e-6), None)
        if i is None:
            return None
        q_bs = self.p.trackers[name][0]
        H, R = self._HR[name]
        s = self.hist[i]
        qm = np.asarray(q_mci_to_st, dtype=float)
        d = _mul(_conj(_mul(s.q, q_bs)), qm)
        if d[3] < 0:
            d = -d
        z = 2.0 * d[:3]
        S = H @ s.P @ H.T + R
        K = s.P @ H.T @ np.linalg.inv(S)
        dx = K @ z
        q = _mul(s.q, _dq(dx[:3]))
        q /= np.linalg.norm(q)
        IKH = np.eye(6) - K @ H
        P = IKH @ s.P @ IKH.T + K @ R @ K.T
        new = _Sample(s.t_s, q, s.b + dx[3:], 0.5 * (P + P.T), s.dtheta)
        later = [self.hist[j].dtheta for j in range(i + 1, len(self.hist))]
        for _ in range(len(self.hist) - i):
            self.hist.pop()
        self.hist.append(new)
        for dth in later:
            self.gyro(dth)
        nis = float(z @ np.linalg.solve(S, z))
        self.nis.append(nis)
        return nis
