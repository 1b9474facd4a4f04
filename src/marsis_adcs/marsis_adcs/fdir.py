"""Failure detection, isolation and recovery of the reaction wheels (no ROS).

A wheel's tachometer against what its commanded torque should give. The motor torque ``u_i``
is the only torque about wheel i's spin axis, so the wheel's absolute spin momentum

    H_i = h_i + J_s a_i . omega          (h_i: the tachometer's J_s x speed relative to the bus)

changes over a control period by exactly ``u_i dt`` (the command held over the period). The
residual over a sliding window of ``window_s``,

    r_i(k) = H_i(k) - H_i(k - W) - sum_{j = k-W}^{k-1} u_i(j) dt        [N m s]

is zero for a healthy wheel whatever the bus, its booms and the disturbances do (to the error
of ``omega``: the truth with ideal sensors, the estimate with flown ones). A wheel that stops
answering its motor (``no_torque``) shows the commanded impulse it did not take; one that
seizes (``stuck``) its lost momentum; a bearing friction its impulse. A residual beyond
``threshold_nms`` is a discrepancy; one that lasts ``persistence_s`` is confirmed, and the wheel
with the largest residual (in thresholds) is isolated: it is commanded no more and the
allocation goes on with the others, if they still span the three axes (four wheels in a
tetrahedron: any three do). A second failure that the rest cannot absorb is reported, not
isolated (the mode manager's decision).

What it cannot see: a torque through a wheel that the software did not command (the paper's
doublet routed through the pitch wheel is, to this monitor, a wheel fault), and a wheel at
rest and never commanded (nothing to compare).
"""
from __future__ import annotations

from collections import deque
from dataclasses import dataclass
from typing import Mapping

import numpy as np

from .allocation import WheelConfig
from .config import ConfigError, number


@dataclass(frozen=True)
class WheelFdirParams:
    """``fdir.wheels`` of the flight software's parameters (fdir.yaml)."""

    enabled: bool
    threshold_nms: float          # |r_i| beyond it: a discrepancy [N m s]
    window_s: float               # the residual's window [s]
    persistence_s: float          # a discrepancy this long is confirmed [s]

    @classmethod
    def from_dict(cls, p: Mapping) -> "WheelFdirParams":
        en = (p.get("fdir") or {}).get("wheels", {}).get("enabled")
        if not isinstance(en, bool):
            raise ConfigError(f"parameter 'fdir.wheels.enabled' = {en!r}: allowed true, false")
        thr = number(p, "fdir.wheels.threshold_nms", 1e-6, 10.0)
        win = number(p, "fdir.wheels.window_s", 1e-3, 100.0)
        per = number(p, "fdir.wheels.persistence_s", 0.0, 100.0)
        if per >= win:
            raise ConfigError(f"parameter 'fdir.wheels.persistence_s' = {per} must be below "
                              f"'fdir.wheels.window_s' = {win} (a seized wheel's residual lasts one window)")
        return cls(en, thr, win, per)


@dataclass(frozen=True)
class Isolation:
    """A confirmed wheel failure: which wheel, when, and the residuals then."""

    wheel: int
    step: int
    residual_nms: tuple
    reconfigured: bool            # the others took over (False: they cannot span the axes)


class WheelMonitor:
    """The residuals of :mod:`this module <.fdir>`, step by step: :meth:`observe` each step's
    tachometers (before the step's command), :meth:`commanded` the torques sent."""

    def __init__(self, params: WheelFdirParams, wheels: WheelConfig, spin_inertia_kgm2: float, dt_s: float):
        self.params, self.wheels, self.js, self.dt = params, wheels, float(spin_inertia_kgm2), float(dt_s)
        self.n = wheels.axes_body.shape[1]
        self.enabled = params.enabled                     # (a telecommand may change it)
        self.w = max(1, int(round(params.window_s / dt_s)))
        self.persist = int(round(params.persistence_s / dt_s))
        self.H: deque = deque(maxlen=self.w + 1)          # absolute spin momenta, the last W + 1 steps
        self.impulse: deque = deque(maxlen=self.w)        # u dt of the last W commands
        self.count = [0] * self.n                         # steps in a row beyond the threshold
        self.residual_nms = [0.0] * self.n
        self.failed: list[int] = []
        self.isolations: list[Isolation] = []
        self._rows = wheels.axes_body.T.tolist()

    def reset(self) -> None:
        """Forget the history (a step with no rate to read the momenta with)."""
        self.H.clear()
        self.impulse.clear()
        self.count = [0] * self.n

    def observe(self, step: int, wheel_momentum_nms, omega_body_mci_rad_s) -> Isolation | None:
        """The step's tachometers (``h_i`` [N m s]) and body rate [rad/s]: the residuals, and the
        isolation this step confirms (or None)."""
        w = [float(x) for x in omega_body_mci_rad_s]
        H = [float(h) + self.js * (a[0] * w[0] + a[1] * w[1] + a[2] * w[2])
             for h, a in zip(wheel_momentum_nms, self._rows)]
        self.H.append(H)
        if len(self.H) < 2 or len(self.impulse) < len(self.H) - 1:
            return None
        first = self.H[0]
        r = []
        for i in range(self.n):
            s = 0.0
            for imp in self.impulse:
                s += imp[i]
            r.append(H[i] - first[i] - s)
        self.residual_nms = r
        if not self.enabled:
            return None
        thr = self.params.threshold_nms
        for i in range(self.n):
            self.count[i] = self.count[i] + 1 if (i not in self.failed and abs(r[i]) > thr) else 0
        due = [i for i in range(self.n) if self.count[i] > self.persist]
        if not due:
            return None
        worst = max(due, key=lambda i: abs(r[i]))
        rest = [i for i in range(self.n) if i != worst and i not in self.failed]
        span = np.linalg.matrix_rank(self.wheels.axes_body[:, rest], tol=1e-6) == 3 if len(rest) >= 3 else False
        iso = Isolation(worst, step, tuple(r), bool(span))
        self.isolations.append(iso)
        self.failed.append(worst)
        self.count[worst] = 0
        return iso

    def commanded(self, motor_torque_nm) -> None:
        """The torques sent for the step just observed [N m]."""
        self.impulse.append([float(u) * self.dt for u in motor_torque_nm])


def without(cfg: WheelConfig, failed) -> WheelConfig:
    """``cfg`` with the ``failed`` wheels commanded no more: their axes are zero columns, so
    the allocation's pseudo-inverse gives them nothing and the others carry the torque."""
    A = cfg.axes_body.copy()
    A[:, list(failed)] = 0.0
    return WheelConfig(A, cfg.max_torque_nm, cfg.max_momentum_nms)


class TrackerWatch:
    """``fdir.trackers``: a star tracker with no valid measurement for ``persistence_s`` is
    dropped (the navigation goes on with the other; both lost: on the gyros alone), and taken
    back at its next valid one. :meth:`step` gives each step's events as ``(severity, code,
    text)``."""

    def __init__(self, names, persistence_s: float):
        self.names = list(names)
        self.persistence_s = float(persistence_s)
        self.last_valid = {n: None for n in self.names}     # the time of each one's last valid measurement
        self.dropped: set = set()

    @classmethod
    def from_dict(cls, p: Mapping) -> "TrackerWatch":
        names = sorted(((p.get("sensors") or {}).get("star_trackers") or {}))
        return cls(names, number(p, "fdir.trackers.persistence_s", 0.0, 1e5))

    def step(self, t_s: float, trackers: list) -> list:
        """``trackers``: the measurements delivered this step ``(name, t_tag_s, valid, q)``."""
        out = []
        for name, t_tag, valid, _ in trackers:
            if valid and name in self.last_valid:
                self.last_valid[name] = max(float(t_tag), self.last_valid[name] or float(t_tag))
                if name in self.dropped:
                    self.dropped.discard(name)
                    out.append(("INFO", "fdir_tracker_recovered", f"star tracker {name} taken back: a valid "
                                f"measurement again"))
        for name in self.names:
            last = self.last_valid[name]
            if name in self.dropped or last is None or t_s - last < self.persistence_s - 1e-9:
                continue
            self.dropped.add(name)
            left = [n for n in self.names if n not in self.dropped]
            out.append(("WARN", "fdir_tracker_lost", f"star tracker {name} dropped: no valid measurement for "
                        f"{self.persistence_s:g} s; " + (f"navigating on {', '.join(left)}" if left else
                                                         "no tracker left: the attitude on the gyros alone")))
        return out
