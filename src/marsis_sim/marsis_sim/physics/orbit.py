"""Keplerian orbit of the spacecraft centre of mass around Mars and its LVLH frame.

The orbit is evaluated in closed form (Kepler's equation solved by Newton iteration), so it
carries no integration error. LVLH axes (this project): x along-track, y nadir (towards the
Mars centre), z orbit normal ``h = r x v``. At the nominal attitude the body axes coincide
with them: body Y (monopole) to nadir, body Z (pitch axis) along the orbit normal.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Mapping

import math

import numpy as np

from .frames import cross3, from_dcm
from ..params import require


@dataclass(frozen=True)
class OrbitParams:
    """Mars and orbit constants [SI]. Angles in radians, times in seconds."""

    mu_m3_s2: float            # Mars gravitational parameter
    mars_radius_m: float       # Mars mean radius (altitude reference)
    periapsis_altitude_m: float
    apoapsis_altitude_m: float
    inclination_rad: float
    raan_rad: float
    arg_periapsis_rad: float
    t_periapsis_s: float       # simulation time of the periapsis passage

    @classmethod
    def from_dict(cls, p: Mapping) -> "OrbitParams":
        rp = require(p, "orbit.periapsis_altitude_m", 1.0, 1e9)
        return cls(
            mu_m3_s2=require(p, "orbit.mu_m3_s2", 1e10, 1e16),
            mars_radius_m=require(p, "orbit.mars_radius_m", 1e5, 1e8),
            periapsis_altitude_m=rp,
            apoapsis_altitude_m=require(p, "orbit.apoapsis_altitude_m", rp, 1e10),
            inclination_rad=np.deg2rad(require(p, "orbit.inclination_deg", 0.0, 180.0)),
            raan_rad=np.deg2rad(require(p, "orbit.raan_deg", -360.0, 360.0)),
            arg_periapsis_rad=np.deg2rad(require(p, "orbit.arg_periapsis_deg", -360.0, 360.0)),
            t_periapsis_s=require(p, "orbit.t_periapsis_s", -1e7, 1e7),
        )


@dataclass(frozen=True)
class OrbitSample:
    """Orbit at one instant. Vectors in MCI [m, m/s]."""

    r_mci_m: np.ndarray
    v_mci_m_s: np.ndarray
    true_anomaly_rad: float
    radius_m: float
    lvlh_rate_rad_s: float       # d(nu)/dt, about LVLH z
    lvlh_accel_rad_s2: float     # d2(nu)/dt2
    C_mci_lvlh: np.ndarray       # columns = LVLH axes in MCI; v_mci = C @ v_lvlh

    @cached_property
    def q_mci_to_lvlh(self) -> np.ndarray:
        return from_dcm(self.C_mci_lvlh)


class KeplerOrbit:
    """Closed-form two-body orbit. ``sample(t)`` gives position, velocity and LVLH."""

    def __init__(self, p: OrbitParams):
        self.p = p
        rp = p.mars_radius_m + p.periapsis_altitude_m
        ra = p.mars_radius_m + p.apoapsis_altitude_m
        self.a = 0.5 * (rp + ra)
        self.e = (ra - rp) / (ra + rp)
        self.rp = rp
        self.n = np.sqrt(p.mu_m3_s2 / self.a**3)                 # mean motion [rad/s]
        self.period_s = 2.0 * np.pi / self.n
        self._cache: dict[float, OrbitSample] = {}
        self._pos_cache: dict[float, tuple] = {}
        self.h = np.sqrt(p.mu_m3_s2 * self.a * (1.0 - self.e**2))  # specific ang. momentum
        ci, si = np.cos(p.inclination_rad), np.sin(p.inclination_rad)
        cO, sO = np.cos(p.raan_rad), np.sin(p.raan_rad)
        cw, sw = np.cos(p.arg_periapsis_rad), np.sin(p.arg_periapsis_rad)
        # perifocal (P toward periapsis, Q, W orbit normal) -> MCI
        self.C_mci_pqw = np.array([
            [cO * cw - sO * sw * ci, -cO * sw - sO * cw * ci, sO * si],
            [sO * cw + cO * sw * ci, -sO * sw + cO * cw * ci, -cO * si],
            [sw * si, cw * si, ci],
        ])
        self._C_rows = self.C_mci_pqw.tolist()

    def eccentric_anomaly(self, t: float) -> float:
        M = self.n * (t - self.p.t_periapsis_s)
        M = np.mod(M + np.pi, 2.0 * np.pi) - np.pi
        E = M if self.e < 0.8 else np.pi * np.sign(M) if M != 0 else 0.0
        for _ in range(50):
            f = E - self.e * math.sin(E) - M
            dE = -f / (1.0 - self.e * math.cos(E))
            E += dE
            if abs(dE) < 1e-15:
                break
        return float(E)

    def sample(self, t: float) -> OrbitSample:
        """Orbit at time ``t`` [s]; the last few samples are cached (RK stages share them)."""
        hit = self._cache.get(t)
        if hit is None:
            hit = self._sample(t)
            if len(self._cache) > 8:
                self._cache.clear()
            self._cache[t] = hit
        return hit

    def position_mci(self, t: float) -> tuple[float, float, float]:
        """Position [m, MCI] at ``t`` alone, in scalar arithmetic: the gravity-gradient torque
        needs it at every integration stage, and :meth:`sample` takes it from here."""
        hit = self._pos_cache.get(t)
        if hit is not None:
            return hit
        E = self.eccentric_anomaly(t)
        e = self.e
        c, s = math.cos(E), math.sin(E)
        # perifocal position from E directly: a (cos E - e), b sin E
        x, y = self.a * (c - e), self.a * math.sqrt(1.0 - e * e) * s
        C = self._C_rows
        hit = (C[0][0] * x + C[0][1] * y, C[1][0] * x + C[1][1] * y, C[2][0] * x + C[2][1] * y)
        if len(self._pos_cache) > 8:
            self._pos_cache.clear()
        self._pos_cache[t] = hit
        return hit

    def _sample(self, t: float) -> OrbitSample:
        E = self.eccentric_anomaly(t)
        e = self.e
        nu = 2.0 * math.atan2(math.sqrt(1 + e) * math.sin(E / 2), math.sqrt(1 - e) * math.cos(E / 2))
        r = self.a * (1.0 - e * math.cos(E))
        mu = self.p.mu_m3_s2
        cn, sn = math.cos(nu), math.sin(nu)
        vs = math.sqrt(mu / (self.a * (1 - e * e)))
        C = self.C_mci_pqw
        r_mci = np.array(self.position_mci(t))
        v_mci = vs * (-sn * C[:, 0] + (e + cn) * C[:, 1])
        nu_dot = self.h / (r * r)
        r_dot = mu / self.h * e * sn
        nu_ddot = -2.0 * self.h * r_dot / r**3
        # LVLH: y to nadir, z the orbit normal (the perifocal W axis), x = y cross z
        y = -r_mci / r
        z = C[:, 2].copy()
        x = cross3(y, z)
        return OrbitSample(r_mci, v_mci, float(nu), float(r), float(nu_dot), float(nu_ddot),
                           np.column_stack([x, y, z]))


def gravity_gradient_torque_q(mu: float, r_mci_m, q_mci_to_body, J_rows) -> np.ndarray:
    """Gravity-gradient torque [N m, body axes] ``3 mu / r^3 u x (J u)`` (``u`` the unit
    position vector in body axes) on a body of inertia ``J`` (nested lists, body axes) at
    ``r_mci_m`` with attitude ``q_mci_to_body`` (scalar last), in scalar arithmetic."""
    x, y, z, w = q_mci_to_body
    rx, ry, rz = r_mci_m
    # r_body = R^T r with R = dcm(q): rotate by the conjugate quaternion
    tx, ty, tz = 2.0 * (y * rz - z * ry), 2.0 * (z * rx - x * rz), 2.0 * (x * ry - y * rx)
    bx = rx - w * tx + (y * tz - z * ty)
    by = ry - w * ty + (z * tx - x * tz)
    bz = rz - w * tz + (x * ty - y * tx)
    r2 = bx * bx + by * by + bz * bz
    r = math.sqrt(r2)
    ux, uy, uz = bx / r, by / r, bz / r
    J0, J1, J2 = J_rows
    jx = J0[0] * ux + J0[1] * uy + J0[2] * uz
    jy = J1[0] * ux + J1[1] * uy + J1[2] * uz
    jz = J2[0] * ux + J2[1] * uy + J2[2] * uz
    k = 3.0 * mu / (r2 * r)
    return np.array((k * (uy * jz - uz * jy), k * (uz * jx - ux * jz), k * (ux * jy - uy * jx)))
