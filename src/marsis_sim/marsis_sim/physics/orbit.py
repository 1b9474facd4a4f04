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

from .frames import axis_angle, dcm, from_dcm, qmul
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


@dataclass
class OrbitSample:
    """Orbit at one instant. Vectors in MCI [m, m/s]. Treat as read-only (samples are cached
    and shared; not frozen, because a frozen dataclass costs microseconds per sample)."""

    r_mci_m: np.ndarray
    v_mci_m_s: np.ndarray
    true_anomaly_rad: float
    radius_m: float
    lvlh_rate_rad_s: float       # d(nu)/dt, about LVLH z
    lvlh_accel_rad_s2: float     # d2(nu)/dt2
    q_mci_to_lvlh: np.ndarray    # scalar last

    @cached_property
    def C_mci_lvlh(self) -> np.ndarray:
        """Columns = LVLH axes in MCI; ``v_mci = C @ v_lvlh``."""
        return dcm(self.q_mci_to_lvlh)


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
        self._pos_cache: dict[float, tuple] = {}       # t -> (position, eccentric anomaly)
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
        # LVLH is the perifocal frame turned about W by nu + 90 deg (x = y cross z along-track,
        # y = -r / |r| nadir, z = W), so q_mci_to_lvlh = q_mci_to_pqw * q_z(nu + pi / 2)
        self._q_pqw = tuple(qmul(from_dcm(self.C_mci_pqw), axis_angle([0, 0, 1], 0.5 * np.pi)).tolist())

    def eccentric_anomaly(self, t: float) -> float:
        """Kepler's equation ``E - e sin E = M``; cached with the position."""
        hit = self._pos_cache.get(t)
        return hit[1] if hit is not None else self._position(t)[1]

    def _solve_kepler(self, t: float) -> float:
        """Halley's iteration (third order) from Smith's starter ``M + e sin M / (1 - sin(M + e)
        + sin M)`` (for e < 0.8; from +/- pi above), in Python floats: 2-3 iterations for Mars
        Express (e = 0.57). A correction below 1e-6 leaves an error of order its cube, so the
        iteration stops there; the residual is at round-off (tests)."""
        e = self.e
        M = (self.n * (t - self.p.t_periapsis_s) + math.pi) % (2.0 * math.pi) - math.pi
        if e < 0.8:
            sM = math.sin(M)
            E = M + e * sM / (1.0 - math.sin(M + e) + sM)
        else:                                      # the starter can overshoot: start at apoapsis
            E = math.copysign(math.pi, M) if M != 0.0 else 0.0
        for _ in range(60):
            s, c = math.sin(E), math.cos(E)
            f, fp = E - e * s - M, 1.0 - e * c
            dE = -f / (fp - 0.5 * f * e * s / fp)
            E += dE
            if abs(dE) < 1e-6:
                break
        return E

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
        return hit[0] if hit is not None else self._position(t)[0]

    def _position(self, t: float):
        E = self._solve_kepler(t)
        e = self.e
        c, s = math.cos(E), math.sin(E)
        # perifocal position from E directly: a (cos E - e), b sin E
        x, y = self.a * (c - e), self.a * math.sqrt(1.0 - e * e) * s
        C = self._C_rows
        hit = ((C[0][0] * x + C[0][1] * y, C[1][0] * x + C[1][1] * y, C[2][0] * x + C[2][1] * y), E)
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
        C = self._C_rows
        vp, vq = -vs * sn, vs * (e + cn)                 # perifocal velocity
        v_mci = np.array((C[0][0] * vp + C[0][1] * vq, C[1][0] * vp + C[1][1] * vq,
                          C[2][0] * vp + C[2][1] * vq))
        nu_dot = self.h / (r * r)
        r_dot = mu / self.h * e * sn
        nu_ddot = -2.0 * self.h * r_dot / r**3
        a, b, c, d = self._q_pqw                         # times q_z(nu): (0, 0, sin, cos)(nu / 2)
        sz, cz = math.sin(0.5 * nu), math.cos(0.5 * nu)
        q = np.array([a * cz + b * sz, b * cz - a * sz, c * cz + d * sz, d * cz - c * sz])
        return OrbitSample(np.array(self.position_mci(t)), v_mci, nu, r, nu_dot, nu_ddot, q)


def gravity_gradient_torque_q(mu: float, r_mci_m, q_mci_to_body, J_rows) -> tuple[float, float, float]:
    """Gravity-gradient torque [N m, body axes] ``3 mu / r^3 u x (J u)`` (``u`` the unit
    position vector in body axes) on a body of inertia ``J`` (nested lists, body axes) at
    ``r_mci_m`` with attitude ``q_mci_to_body`` (scalar last), in scalar arithmetic (three
    floats: the plant evaluates it at every integration stage)."""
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
    return (k * (uy * jz - uz * jy), k * (uz * jx - ux * jz), k * (ux * jy - uy * jx))
