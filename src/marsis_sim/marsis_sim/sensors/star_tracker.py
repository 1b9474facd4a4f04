"""An autonomous star tracker: its frame's attitude in inertial space (MCI here), with the
errors of its kind, or no valid measurement when the Sun or the lit Mars disc is inside its
exclusion cones (the Sun's, and the Mars disc's: in its field of view the planet hides the
stars and its lit limb blinds the tracker).

The tracker's frame ``st`` (z its boresight) is fixed to the body by its mounting
(``q_body_to_st``). A measurement taken at ``t`` (its time tag; it reaches the flight software
``latency_s`` later) is ``q_mci_to_st(t) * dq``, ``dq`` the small rotation (tracker axes)

    bias (a fixed misalignment) + low-frequency error (a sinusoid per axis, e.g. thermo-elastic
    over the orbit) + white noise (``noise_cross_boresight_rad`` about x and y,
    ``noise_about_boresight_rad`` about z: a tracker sees its roll worst).

Draws come from ``(seed, tracker, sample)`` alone.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Mapping

import numpy as np

from ..params import ParameterError, require, require_vector
from ..physics.frames import axis_angle, dcm, from_dcm, qmul
from .common import Draws, normals, unit_vector


def _blinded(p: Mapping, f: str) -> tuple:
    """``(from_s, until_s)`` of ``{f}.blinded_from_s`` and ``{f}.blinded_until_s`` (equal: never
    blinded), or one line naming them."""
    a = require(p, f"{f}.blinded_from_s", 0.0, 1e7, default=0.0)
    b = require(p, f"{f}.blinded_until_s", 0.0, 1e7, default=0.0)
    if b < a:
        raise ParameterError(f"parameter '{f}.blinded_until_s' = {b:g} is before '{f}.blinded_from_s' = {a:g}: "
                             f"allowed a window from <= until (equal: never blinded)")
    return ((a, b),) if b > a else ()


@dataclass(frozen=True)
class StarTrackerParams:
    name: str
    boresight_body: np.ndarray          # unit, body axes
    roll_rad: float                     # the tracker's x axis turned about the boresight
    noise_cross_boresight_rad: float    # 1 sigma, about x and about y each
    noise_about_boresight_rad: float    # 1 sigma, about z
    bias_rad: np.ndarray                # fixed rotation vector, tracker axes (misalignment)
    low_frequency_rad: np.ndarray       # amplitude per tracker axis
    low_frequency_period_s: float
    update_rate_hz: float
    latency_s: float
    sun_exclusion_rad: float            # half-angle of the cone about the boresight the Sun must stay out of
    mars_exclusion_margin_rad: float    # the disc's edge must stay this far outside the half field of view
    field_of_view_rad: float            # half field of view
    seed: int
    blinded_s: tuple = ()               # (from_s, until_s): no valid measurement taken then; () never

    @classmethod
    def from_dict(cls, p: Mapping, name: str, prefix: str = "star_trackers") -> "StarTrackerParams":
        f = f"{prefix}.{name}"
        b = unit_vector(p, f"{f}.boresight_body")
        deg = math.pi / 180.0
        return cls(name, b, deg * require(p, f"{f}.roll_deg", -180.0, 180.0),
                   require(p, f"{f}.noise_cross_boresight_rad", 0.0, 1e-2),
                   require(p, f"{f}.noise_about_boresight_rad", 0.0, 1e-2),
                   require_vector(p, f"{f}.bias_rad", 3, -1e-2, 1e-2),
                   require_vector(p, f"{f}.low_frequency_rad", 3, 0.0, 1e-2),
                   require(p, f"{f}.low_frequency_period_s", 1.0, 1e7),
                   require(p, f"{f}.update_rate_hz", 0.01, 100.0),
                   require(p, f"{f}.latency_s", 0.0, 10.0),
                   deg * require(p, f"{f}.sun_exclusion_deg", 0.0, 90.0),
                   deg * require(p, f"{f}.mars_exclusion_margin_deg", 0.0, 90.0),
                   deg * require(p, f"{f}.half_field_of_view_deg", 0.1, 45.0),
                   require(p, f"{f}.seed", 0, 2**31 - 1, kind=int), _blinded(p, f))

    def q_body_to_st(self) -> np.ndarray:
        """The mounting: the tracker's axes (columns: x, y, z = boresight) in body axes."""
        z = self.boresight_body / np.linalg.norm(self.boresight_body)
        u, v = normals(z)
        c, s = math.cos(self.roll_rad), math.sin(self.roll_rad)
        x = c * u + s * v
        return from_dcm(np.column_stack([x, np.cross(z, x), z]))


@dataclass(frozen=True)
class Measurement:
    t_s: float                          # when it was taken (its time tag)
    q_mci_to_st: np.ndarray             # scalar last
    valid: bool
    why: str                            # "" when valid: "sun" or "mars" inside its exclusion, "blinded"


class StarTracker:
    def __init__(self, p: StarTrackerParams, index: int = 0):
        self.p, self.index = p, index
        self.q_bs = p.q_body_to_st()
        self.period_s = 1.0 / p.update_rate_hz
        self.draws = Draws((p.seed, index), 11, 3)

    def error_rad(self, k: int, t_s: float) -> np.ndarray:
        """The rotation vector of sample ``k`` taken at ``t_s`` (tracker axes): bias, low-frequency
        error and noise."""
        p = self.p
        sig = np.array([p.noise_cross_boresight_rad, p.noise_cross_boresight_rad, p.noise_about_boresight_rad])
        lf = p.low_frequency_rad * math.sin(2 * math.pi * t_s / p.low_frequency_period_s)
        return p.bias_rad + lf + sig * self.draws.row(k)

    def excluded(self, q_mci_to_body, r_mci_m, sun_mci, mars_radius_m: float, t_s: float | None = None) -> str:
        """``"blinded"`` (inside one of its ``blinded_s`` windows at ``t_s``: a stray light, a
        failure, a blinding), ``"sun"``, ``"mars"`` or "" (nothing in the way) for the tracker at this attitude and
        position (``sun_mci``: the unit vector to the Sun): the Sun inside its exclusion cone, or
        the Mars disc (``mars_radius_m``, orbit.yaml's) inside its field of view and margin."""
        p = self.p
        bore = dcm(qmul(np.asarray(q_mci_to_body, dtype=float), self.q_bs))[:, 2]     # boresight in MCI
        if t_s is not None and any(a <= t_s < b for a, b in p.blinded_s):
            return "blinded"
        if math.acos(max(-1.0, min(1.0, float(bore @ sun_mci)))) < p.sun_exclusion_rad:
            return "sun"
        r = np.asarray(r_mci_m, dtype=float)
        d = float(np.linalg.norm(r))
        to_mars = -r / d
        disc = math.asin(min(1.0, mars_radius_m / d))          # the disc's apparent radius
        if math.acos(max(-1.0, min(1.0, float(bore @ to_mars)))) < disc + p.field_of_view_rad + \
                p.mars_exclusion_margin_rad:
            return "mars"
        return ""

    def measure(self, k: int, t_s: float, q_mci_to_body, r_mci_m, sun_mci, mars_radius_m: float) -> Measurement:
        """Sample ``k`` of the truth at ``t_s`` (the body's attitude and position then)."""
        why = self.excluded(q_mci_to_body, r_mci_m, sun_mci, mars_radius_m, t_s)
        q_true = qmul(np.asarray(q_mci_to_body, dtype=float), self.q_bs)
        e = self.error_rad(k, t_s)
        ang = float(np.linalg.norm(e))
        q = qmul(q_true, axis_angle(e, ang)) if ang > 0 else q_true
        return Measurement(float(t_s), q if q[3] >= 0 else -q, not why, why)

