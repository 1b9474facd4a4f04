"""Reaction-wheel torque allocation with torque and momentum limits.

Wheel i spins about the unit axis ``a_i`` (column i of the 3 x N matrix ``A``, body axes).
A motor torque ``u_i`` applies ``-u_i a_i`` to the bus, so a requested bus torque ``tau``
needs ``A u = -tau``. The unlimited solution is the minimum-norm one, ``u = -pinv(A) tau``.

Limits: ``|u_i| <= max_torque_nm`` and the wheel's spin momentum must stay within
``+/- max_momentum_nms`` over the control period ``dt``. They are enforced by the
redistributed pseudo-inverse: wheels that would exceed a bound are fixed at it, and the
remaining wheels are re-solved (minimum norm) for what is still missing; with N > 3 the
redundant wheels take over from a saturated one. Whatever cannot be delivered is reported.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Mapping

import math

import numpy as np

from .config import ConfigError, number, vector


@dataclass(frozen=True)
class WheelConfig:
    axes_body: np.ndarray          # 3 x N, unit columns
    max_torque_nm: float
    max_momentum_nms: float

    @cached_property
    def pinv(self) -> np.ndarray:
        """Minimum-norm pseudo-inverse of ``axes_body`` (N x 3), computed once."""
        return np.linalg.pinv(self.axes_body)

    @cached_property
    def rows(self) -> tuple[list, list]:
        """``(pinv, axes_body)`` as nested lists of floats, made once (the per-step arithmetic)."""
        return self.pinv.tolist(), self.axes_body.tolist()

    @classmethod
    def from_dict(cls, p: Mapping) -> "WheelConfig":
        flat = vector(p, "wheels.axes_body")
        if flat.size % 3 or flat.size < 9:
            raise ConfigError("parameter 'wheels.axes_body' must hold 3 values per wheel, "
                              f"at least 3 wheels; got {flat.size} values")
        A = flat.reshape(-1, 3).T
        if np.any(np.abs(np.linalg.norm(A, axis=0) - 1.0) > 1e-6):
            raise ConfigError("parameter 'wheels.axes_body' must hold unit vectors")
        if np.linalg.matrix_rank(A, tol=1e-6) < 3:
            raise ConfigError("parameter 'wheels.axes_body' must span 3-D space")
        return cls(A, number(p, "wheels.max_torque_nm", 1e-4, 100.0),
                   number(p, "wheels.max_momentum_nms", 1e-3, 1e4))


@dataclass
class Allocation:
    motor_torque_nm: np.ndarray    # per wheel, what is sent
    torque_body_nm: np.ndarray     # the bus torque it delivers, -A u
    torque_limited: np.ndarray     # bool per wheel: at the torque bound
    momentum_limited: np.ndarray   # bool per wheel: at a momentum bound


def allocate(cfg: WheelConfig, tau_body_nm: np.ndarray, wheel_momentum_nms: np.ndarray,
             dt_s: float) -> Allocation:
    """Motor torques that best produce ``tau_body_nm`` within the limits (see module doc)."""
    tau = np.asarray(tau_body_nm, dtype=float)
    h = np.asarray(wheel_momentum_nms, dtype=float)
    A = cfg.axes_body
    n = A.shape[1]
    if tau.shape != (3,) or not all(map(math.isfinite, tau.tolist())):
        raise ValueError(f"tau_body_nm must be 3 finite values, got {tau}")
    if h.shape != (n,) or not all(map(math.isfinite, h.tolist())):
        raise ValueError(f"wheel_momentum_nms must be {n} finite values, got {h}")
    if not dt_s > 0:
        raise ValueError(f"dt_s must be > 0, got {dt_s}")
    # bounds: torque limit intersected with what keeps |h| <= h_max after dt
    # (in Python floats: a few wheels cost less so than as arrays)
    t_max, h_max = cfg.max_torque_nm, cfg.max_momentum_nms
    hw = h.tolist()
    lo = [max(-t_max, min((-h_max - x) / dt_s, 0.0)) for x in hw]
    hi = [min(t_max, max((h_max - x) / dt_s, 0.0)) for x in hw]
    P, A_rows = cfg.rows
    ul = minimum_norm(P, tau.tolist())
    if all(a <= ui <= b for a, ui, b in zip(lo, ul, hi)):
        none = np.zeros(n, dtype=bool)          # the usual case: no limit is touched
        return Allocation(np.array(ul), np.array(bus_torque(A_rows, ul)), none, none.copy())
    return _redistribute(cfg, tau, np.array(lo), np.array(hi))


def minimum_norm(P, tau) -> list:
    """``-pinv(A) tau`` written out, wheel by wheel (components: floats, or arrays of cases)."""
    return [-(row[0] * tau[0] + row[1] * tau[1] + row[2] * tau[2]) for row in P]


def bus_torque(A, u) -> list:
    """``-A u``, the bus torque the motor torques deliver, written out."""
    out = []
    for row in A:
        s = row[0] * u[0]
        for j in range(1, len(u)):
            s = s + row[j] * u[j]
        out.append(-s)
    return out


class AllocationBatch:
    """The wheel configurations of B cases, laid out once for :meth:`allocate`: case b's motor
    torques are ``allocate(cfgs[b], ...)``'s, bit for bit (the usual case, no limit touched,
    column by column; the others case by case). A case whose inputs are not finite gets zero
    torque (the node's FAULT mode)."""

    def __init__(self, cfgs: list[WheelConfig]):
        self.cfgs = list(cfgs)
        n = cfgs[0].axes_body.shape[1]
        self.P = [[np.array([c.pinv[j, i] for c in cfgs]) for i in range(3)] for j in range(n)]
        self.t_max = np.array([c.max_torque_nm for c in cfgs])[:, None]
        self.h_max = np.array([c.max_momentum_nms for c in cfgs])[:, None]

    def allocate(self, tau_body_nm: np.ndarray, wheel_momentum_nms: np.ndarray, dt_s: float) -> np.ndarray:
        """The motor torques (B, N) for the body torques (B, 3) and wheel momenta (B, N)."""
        tau = np.asarray(tau_body_nm, dtype=float)
        h = np.asarray(wheel_momentum_nms, dtype=float)
        u = np.stack(minimum_norm(self.P, [tau[:, i] for i in range(3)]), axis=1)
        lo = np.maximum(-self.t_max, np.minimum((-self.h_max - h) / dt_s, 0.0))
        hi = np.minimum(self.t_max, np.maximum((self.h_max - h) / dt_s, 0.0))
        finite = np.isfinite(tau).all(axis=1) & np.isfinite(h).all(axis=1)
        inside = ((lo <= u) & (u <= hi)).all(axis=1) & finite
        for b in np.nonzero(~inside & finite)[0]:
            u[b] = allocate(self.cfgs[b], tau[b], h[b], dt_s).motor_torque_nm
        u[~finite] = 0.0
        return u


def allocate_batch(cfgs: list[WheelConfig], tau_body_nm: np.ndarray, wheel_momentum_nms: np.ndarray,
                   dt_s: float) -> np.ndarray:
    """The motor torques (B, N) of B cases at once (:class:`AllocationBatch`, for one call)."""
    return AllocationBatch(cfgs).allocate(tau_body_nm, wheel_momentum_nms, dt_s)


def _redistribute(cfg: WheelConfig, tau: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> Allocation:
    """A limit is touched: the redistributed pseudo-inverse (see the module doc)."""
    A = cfg.axes_body
    n = A.shape[1]
    t_max = cfg.max_torque_nm
    u = np.zeros(n)
    free = np.ones(n, dtype=bool)
    for _ in range(n):
        missing = -tau - A[:, ~free] @ u[~free]
        u[free] = (cfg.pinv if free.all() else np.linalg.pinv(A[:, free])) @ missing
        viol = free & ((u < lo - 1e-15) | (u > hi + 1e-15))
        if not viol.any():
            break
        u[viol] = np.clip(u[viol], lo[viol], hi[viol])
        free &= ~viol
        if not free.any():
            break
    u = np.clip(u, lo, hi)
    at_lo, at_hi = np.isclose(u, lo, rtol=0, atol=1e-12), np.isclose(u, hi, rtol=0, atol=1e-12)
    bound = (at_lo | at_hi) & ~free
    torque_lim = bound & ((at_lo & (lo == -t_max)) | (at_hi & (hi == t_max)))
    mom_lim = bound & ~torque_lim
    return Allocation(u, -A @ u, torque_lim, mom_lim)
