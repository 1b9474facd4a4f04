"""A triad of rate-integrating (ring laser) gyros: each measures the angle its body turned
about its sensing axis over a sample interval (delta angles, as a real gyro accumulates
pulses), not a sampled rate.

Per gyro i, sample interval ``dt`` (IEEE Std 952's error model, discretised):

    dtheta_i = (1 + s_i) a_i' . int(omega dt) + b_i dt + N sqrt(dt) w_1
    b_i      = b0_i + r_i + g_i,   r_i += K sqrt(dt) w_2   (rate random walk)
    g_i      = phi g_i + sigma_B sqrt(1 - phi^2) w_3,  phi = exp(-dt / tau)   (bias instability)

with ``a_i'`` the nominal axis turned by its misalignment, ``s_i`` the scale-factor error,
``N`` the angle random walk, ``K`` the rate random walk, and the output quantised to whole
pulses of ``quantization_rad`` with the remainder carried (the quantisation error never
accumulates). The body rate is taken linear over each interval (the plant's rates at its
ends). Every draw comes from ``(seed, block, stream)`` alone: the same measurements in every
tier and whatever else runs.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Mapping

import numpy as np

from ..params import ParameterError, require, require_vector
from .common import Draws, normals

BLOCK = 1024                 # samples of draws made at once


@dataclass(frozen=True)
class GyroParams:
    """The triad's figures (SI: rad, s); see ``ros_ws/config/sensors.yaml`` for their sources."""

    axes_body: np.ndarray                 # 3 x 3, row i the nominal sensing axis of gyro i (unit)
    sample_rate_hz: float
    angle_random_walk_rad_sqrt_s: float   # N
    rate_random_walk_rad_s_sqrt_s: float  # K
    bias_instability_rad_s: float         # sigma_B, the Gauss-Markov bias's standard deviation
    bias_correlation_s: float             # tau
    initial_bias_rad_s: np.ndarray        # b0, per gyro
    scale_factor_error: np.ndarray        # s, per gyro (dimensionless; 1e-5 = 10 ppm)
    misalignment_rad: np.ndarray          # 3 x 2: each axis's tilt about two directions normal to it
    quantization_rad: float               # one pulse (0: none)
    seed: int

    @classmethod
    def from_dict(cls, p: Mapping, prefix: str = "gyros") -> "GyroParams":
        axes = require_vector(p, f"{prefix}.axes_body", 9, -1.0, 1.0).reshape(3, 3)
        if np.any(np.abs(np.linalg.norm(axes, axis=1) - 1.0) > 1e-9) or abs(np.linalg.det(axes)) < 1e-3:
            raise ParameterError(f"parameter '{prefix}.axes_body' must hold three unit vectors that span "
                                 f"3-D space, got {axes.ravel().tolist()}")
        return cls(axes, require(p, f"{prefix}.sample_rate_hz", 0.1, 1e4),
                   require(p, f"{prefix}.angle_random_walk_rad_sqrt_s", 0.0, 1e-2),
                   require(p, f"{prefix}.rate_random_walk_rad_s_sqrt_s", 0.0, 1e-3),
                   require(p, f"{prefix}.bias_instability_rad_s", 0.0, 1e-2),
                   require(p, f"{prefix}.bias_correlation_s", 1e-3, 1e7),
                   require_vector(p, f"{prefix}.initial_bias_rad_s", 3, -1e-2, 1e-2),
                   require_vector(p, f"{prefix}.scale_factor_error", 3, -0.1, 0.1),
                   require_vector(p, f"{prefix}.misalignment_rad", 6, -0.1, 0.1).reshape(3, 2),
                   require(p, f"{prefix}.quantization_rad", 0.0, 1e-2),
                   require(p, f"{prefix}.seed", 0, 2**31 - 1, kind=int))

    def sensing_matrix(self) -> np.ndarray:
        """3 x 3: row i is gyro i's true sensing axis in body axes times ``1 + s_i``."""
        rows = []
        for a, (m1, m2), s in zip(self.axes_body, self.misalignment_rad, self.scale_factor_error):
            u, v = normals(a)
            t = a + m1 * u + m2 * v
            rows.append((1.0 + s) * t / np.linalg.norm(t))
        return np.array(rows)


class GyroTriad:
    """The gyros' state (their biases and pulse counters) between samples."""

    def __init__(self, p: GyroParams):
        self.p = p
        self.dt = 1.0 / p.sample_rate_hz
        self.S = p.sensing_matrix().tolist()
        self.phi = math.exp(-self.dt / p.bias_correlation_s)
        self.k = 0                                   # samples taken
        # ARW, RRW, bias instability per gyro; row 0 of block 0 is the stationary start
        self.draws = Draws((p.seed,), 7, 9, BLOCK)
        z = self.draws.row(0)
        self.walk = [0.0, 0.0, 0.0]
        self.markov = [p.bias_instability_rad_s * float(x) for x in z[6:9]]   # stationary start
        self.angle = [0.0, 0.0, 0.0]                 # the continuous angle, pulses counted off it
        self.pulses = [0, 0, 0]

    def sample(self, omega_start_body, omega_end_body) -> tuple[float, float, float]:
        """The delta angles [rad] of the next sample interval, the body rate [rad/s, body]
        going linearly from ``omega_start_body`` to ``omega_end_body`` over it."""
        p, dt, S = self.p, self.dt, self.S
        w = self.draws.row(self.k + 1).tolist()
        self.k += 1
        half = 0.5 * dt
        th = [half * (float(a) + float(b)) for a, b in zip(omega_start_body, omega_end_body)]
        sq = math.sqrt(dt)
        c = p.bias_instability_rad_s * math.sqrt(1.0 - self.phi * self.phi)
        out = []
        for i in range(3):
            bias = float(p.initial_bias_rad_s[i]) + self.walk[i] + self.markov[i]
            d = S[i][0] * th[0] + S[i][1] * th[1] + S[i][2] * th[2] + bias * dt \
                + p.angle_random_walk_rad_sqrt_s * sq * w[i]
            self.walk[i] += p.rate_random_walk_rad_s_sqrt_s * sq * w[3 + i]
            self.markov[i] = self.phi * self.markov[i] + c * w[6 + i]
            if p.quantization_rad > 0:
                self.angle[i] += d
                n = math.floor(self.angle[i] / p.quantization_rad)
                d = (n - self.pulses[i]) * p.quantization_rad
                self.pulses[i] = n
            out.append(d)
        return out[0], out[1], out[2]

    def run(self, omega_body: np.ndarray) -> np.ndarray:
        """(n, 3) delta angles for the body rates (n + 1, 3) at the sample instants."""
        w = np.asarray(omega_body, dtype=float)
        return np.array([self.sample(w[k], w[k + 1]) for k in range(w.shape[0] - 1)])


def allan_variance_gyro(p: GyroParams, tau_s: np.ndarray) -> np.ndarray:
    """The Allan variance [rad^2/s^2] of the triad's rate output ``dtheta / dt`` at rest, at
    the averaging times ``tau_s``, from its figures (IEEE Std 952): angle random walk
    ``N^2 / tau``, rate random walk ``K^2 tau / 3``, the Gauss-Markov bias
    ``2 sigma^2 T / tau [1 - T / (2 tau) (3 - 4 e^(-tau/T) + e^(-2 tau/T))]`` and quantisation
    ``q^2 / (4 tau^2)``."""
    tau = np.asarray(tau_s, dtype=float)
    T, s2 = p.bias_correlation_s, p.bias_instability_rad_s ** 2
    x = tau / T
    gm = 2 * s2 * T / tau * (1 - (3 - 4 * np.exp(-x) + np.exp(-2 * x)) / (2 * x))
    return (p.angle_random_walk_rad_sqrt_s ** 2 / tau + p.rate_random_walk_rad_s_sqrt_s ** 2 * tau / 3 + gm
            + p.quantization_rad ** 2 / (4 * tau ** 2))
