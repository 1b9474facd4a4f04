"""One control step of the flight software, as the ADCS node and the in-process controllers
both run it (no ROS): the wheels' FDIR on the tachometers, the attitude law, the off-loading
by the thrusters where the parameters hold them, and the allocation to the wheels in use.

``fdir`` in the parameters (fdir.yaml) turns the wheels' monitor on (:mod:`.fdir`);
``unloading`` (thrusters.yaml) the off-loading (:mod:`.thrusters`). Without either, a step is
the paper's law and allocation, the same arithmetic as before they existed.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

from .allocation import Allocation, WheelConfig, allocate
from .config import number
from .control_law import ControlOutput, NadirHoldLaw
from .fdir import Isolation, WheelFdirParams, WheelMonitor, without


@dataclass
class Event:
    """Something the software did that the ground should know: ``severity`` INFO, WARN or
    ERROR (as marsis_msgs/Event), a machine-readable ``code`` and one line of ``text``."""

    step: int
    severity: str
    code: str
    text: str


@dataclass
class StepCommand:
    """A step's answer: the motor torques [N m] and the thrusters' on-times [s] (None: the
    software has no thrusters), with the law's and the allocation's details."""

    motor_torque_nm: np.ndarray
    thruster_on_time_s: np.ndarray | None
    law: ControlOutput
    allocation: Allocation
    events: list = field(default_factory=list)


@dataclass
class Knowledge:
    """What the software knows at a step: its attitude (the truth with ideal sensors, its
    estimate with flown ones), the navigation solution's LVLH and the sun sensors' readings
    ``(name, t_s, valid, sun_body)``; ``attitude_sigma_rad`` the estimate's largest 1-sigma
    attitude error (NaN: no covariance, the truth)."""

    q_lvlh_to_body: tuple
    omega_body_mci_rad_s: tuple
    lvlh_rate_rad_s: float
    lvlh_accel_rad_s2: float
    q_mci_to_lvlh: tuple | None = None
    sun: list = field(default_factory=list)
    attitude_sigma_rad: float = float("nan")
    orbit: object = None                 # guidance.KeplerOrbit of the navigation solution (modes only)

    @property
    def q_mci_to_body(self) -> tuple:
        from .attitude import quat_product
        return quat_product(self.q_mci_to_lvlh, self.q_lvlh_to_body)


class AttitudeSoftware:
    """The flight software's control step on its attitude knowledge (the truth with ideal
    sensors, its estimate with flown ones) and the wheels' tachometers. With ``modes`` in the
    parameters (modes.yaml) it has the modes and telecommands of :mod:`.modes`; without, it is
    the nadir hold alone."""

    def __init__(self, p: Mapping, dt_s: float, sun_sensors: bool = False):
        self.dt = float(dt_s)
        self.law = NadirHoldLaw.from_dict(p)
        self.wheels_all = self.wheels = WheelConfig.from_dict(p)
        self.names = list((p.get("wheels") or {}).get("names") or [f"wheel {i}" for i in range(self.n_wheels)])
        self.unloader = None
        self.propellant_kg = 0.0          # the software's own count, from the on-times it commanded
        self._unload_from = (0.0, 0.0)    # an off-loading's start: the propellant then, its worst error
        if "unloading" in p:
            from .thrusters import Unloader
            self.unloader = Unloader(p)
            self._kg_per_s = self.unloader.cfg.thrust_n / (number(p, "thrusters.isp_s", 1.0, 1e4) * 9.80665)
        self.fdir = None
        if "fdir" in p and "wheels" in (p.get("fdir") or {}):
            self.fdir = WheelMonitor(WheelFdirParams.from_dict(p), self.wheels_all,
                                     number(p, "wheels.spin_inertia_kgm2", 1e-6, 100.0), self.dt)
        self.estimate_watch = EstimateWatch.from_dict(p, self.dt) if "estimate" in (p.get("fdir") or {}) else None
        self.tracker_watch = None
        if "trackers" in (p.get("fdir") or {}) and sun_sensors:        # (the flown sensors only)
            from .fdir import TrackerWatch
            self.tracker_watch = TrackerWatch.from_dict(p)
        self.modes = self.safe = None
        if "modes" in p:
            from .modes import ModeManager
            why = ("" if sun_sensors and self.unloader is not None else
                   "it needs the sun sensors (sensors: flown)" if not sun_sensors else
                   "it needs the thrusters (thrusters.yaml)")
            self.modes = ModeManager(p, can_safe=why, can_unload="" if self.unloader else "no thrusters (thrusters.yaml)")
            self.mu_m3_s2 = number(p, "orbit.mu_m3_s2", 1e5, 1e21)      # (orbit.yaml: the way back to nadir)
            if not why:
                from .safe_mode import SafeParams, SunAcquisition
                from .thrusters import ThrusterAllocator
                self.safe = SunAcquisition(SafeParams.from_dict(p), self.dt)
                self.safe_thrusters = ThrusterAllocator(self.unloader.cfg)

    @property
    def n_wheels(self) -> int:
        return self.wheels_all.axes_body.shape[1]

    @property
    def n_thrusters(self) -> int:
        return 0 if self.unloader is None else len(self.unloader.cfg.names)

    @property
    def mode(self) -> str:
        return "nadir" if self.modes is None else self.modes.mode

    @property
    def wheels_in_use(self) -> list[bool]:
        failed = set(self.fdir.failed) if self.fdir is not None else set()
        return [i not in failed for i in range(self.n_wheels)]

    def idle(self) -> None:
        """A step with no attitude to control (no estimate yet): zero torques sent, and the
        wheels' monitor starts its window again (it needs the body rate)."""
        if self.fdir is not None:
            self.fdir.reset()

    def unload_reason(self, h) -> str:
        """Why an off-loading cannot start now ("" when it can)."""
        if self.unloader is None:
            return "no thrusters (thrusters.yaml)"
        size = float(np.linalg.norm(self.wheels_all.axes_body @ np.asarray(h, dtype=float)))
        if size < self.unloader.law.p.stop_nms:
            return (f"the wheels' momentum, {size:.3g} N m s, is already below the off-loading's "
                    f"stop ({self.unloader.law.p.stop_nms:g} N m s)")
        return ""

    def step(self, k: int, q_lvlh_to_body, omega_body_mci_rad_s, lvlh_rate_rad_s: float,
             lvlh_accel_rad_s2: float, wheel_momentum_nms, q_mci_to_lvlh=None, sun=(),
             attitude_sigma_rad: float = float("nan"), r_mci_m=None, v_mci_m_s=None, trackers=()) -> StepCommand:
        """Step ``k``'s command. ValueError for an input the law refuses (the caller sends zero
        torque; the wheels' monitor is told so)."""
        h = np.asarray(wheel_momentum_nms, dtype=float)
        if h.size != self.n_wheels:
            raise ValueError(f"WheelState.momentum_nms has {h.size} wheels, the ADCS is "
                             f"configured for {self.n_wheels}")
        kn = Knowledge(q_lvlh_to_body, omega_body_mci_rad_s, lvlh_rate_rad_s, lvlh_accel_rad_s2,
                       None if q_mci_to_lvlh is None else tuple(float(x) for x in q_mci_to_lvlh), list(sun),
                       attitude_sigma_rad)
        if self.modes is not None and r_mci_m is not None:
            from .guidance import KeplerOrbit
            kn.orbit = KeplerOrbit(tuple(r_mci_m), tuple(v_mci_m_s), self.mu_m3_s2)
        events = []
        if self.fdir is not None:
            iso = self.fdir.observe(k, h.tolist(), omega_body_mci_rad_s)
            if iso is not None:
                events.append(self._isolated(iso))
                if not iso.reconfigured:
                    events += self._to_safe(k, "the wheels cannot hold the attitude")
        if self.tracker_watch is not None:
            events += [Event(k, *e) for e in self.tracker_watch.step(k * self.dt, trackers)]
        if self.estimate_watch is not None and self.estimate_watch.step(attitude_sigma_rad):
            events.append(Event(k, "ERROR", "fdir_estimate_uncertain",
                                f"the attitude estimate's 1-sigma error, {attitude_sigma_rad:.3g} rad, above "
                                f"{self.estimate_watch.max_sigma_rad:g} rad for {self.estimate_watch.persistence_s:g} s"))
            events += self._to_safe(k, "the attitude estimate is too uncertain")
        if self.modes is not None:
            for tc in self.modes.due(k * self.dt):
                events += self._run(k, tc, kn, h)
        try:
            on_s = None
            if self.mode == "safe":
                return self._safe_step(k, kn, events)
            out = self._law(k, kn, events)
            tau = out.torque_body_nm
            if self.unloader is not None and self.mode == "slew":    # (a slew's momentum in the wheels is
                on_s = np.zeros(self.n_thrusters)                     # the body's, given back at its end)
            elif self.unloader is not None:     # the wheels leave out what the thrusters will put on the bus
                was = self.unloader.active
                on_s, thrust = self.unloader.step(self.wheels_all.axes_body @ h, self.dt)
                tau = tau - thrust
                events += self._unloading_report(k, was, h, out.attitude_error_angle_rad)
            alloc = allocate(self.wheels, tau, h, self.dt)
        except ValueError:
            if self.fdir is not None:       # zero torque goes out (the caller's FAULT)
                self.fdir.commanded(np.zeros(self.n_wheels))
            raise
        if self.fdir is not None:
            self.fdir.commanded(alloc.motor_torque_nm)
        if on_s is not None:
            self.propellant_kg += float(np.sum(on_s)) * self._kg_per_s
        return StepCommand(alloc.motor_torque_nm, on_s, out, alloc, events)

    def _unloading_report(self, k: int, was: bool, h, error_rad: float) -> list:
        """The off-loading's start and end as events; the end says how far the attitude was
        from its command meanwhile and the propellant it took (the software's own count)."""
        now = self.unloader.active
        size = float(np.linalg.norm(self.wheels_all.axes_body @ h))
        if now and not was:
            self._unload_from = (self.propellant_kg, 0.0)
        if now or was:
            kg0, worst = self._unload_from
            self._unload_from = (kg0, max(worst, float(error_rad)))
        if now == was:
            return []
        if now:
            return [Event(k, "INFO", "unloading_started", f"wheel off-loading started: the wheels' momentum {size:.3f} N m s")]
        kg0, worst = self._unload_from
        return [Event(k, "INFO", "unloading_ended", f"wheel off-loading ended: the wheels' momentum {size:.3f} N m s; "
                      f"the attitude within {np.degrees(worst):.4f} deg of its command meanwhile; "
                      f"{self.propellant_kg - kg0 + 0.0:.6f} kg of propellant")]

    def step_blind(self, k: int, omega_body_rad_s, wheel_momentum_nms, sun=()) -> StepCommand | None:
        """A step with no attitude estimate (no star tracker solution yet, flown sensors): the
        timeline's telecommands still run (those that need an attitude are refused), and safe
        mode acts, its law needing none (the gyros' raw rate, the sun sensors). None: nothing
        to command (standby); else its command (``law`` None: standby, with the events)."""
        if self.modes is None or omega_body_rad_s is None:
            return None
        h = np.asarray(wheel_momentum_nms, dtype=float)
        kn = Knowledge(None, tuple(float(x) for x in omega_body_rad_s), float("nan"), float("nan"), None, list(sun))
        events = []
        for tc in self.modes.due(k * self.dt):
            events += self._run(k, tc, kn, h)
        if self.mode == "safe":
            c = self._safe_step(k, kn, events)
        else:
            c = StepCommand(np.zeros(self.n_wheels), None if self.unloader is None else np.zeros(self.n_thrusters),
                            None, _no_wheel_torque(self.n_wheels), events)
        if self.fdir is not None:           # (no rate to read the momenta with: its window starts again)
            self.fdir.reset()
        return c

    # ---- the modes ----
    def _law(self, k: int, kn: Knowledge, events: list) -> ControlOutput:
        """The pointing law of the mode: nadir (the paper's), inertial or a slew's segments."""
        mode = self.mode
        if mode == "nadir":
            return self.law.compute(kn.q_lvlh_to_body, kn.omega_body_mci_rad_s, kn.lvlh_rate_rad_s,
                                    kn.lvlh_accel_rad_s2)
        from .guidance import track
        st = self.modes.state
        kp, kd, J, _ = self.law._constants
        if kn.q_mci_to_lvlh is None:
            raise ValueError(f"mode {mode}: no navigation solution (q_mci_to_lvlh)")
        t = k * self.dt
        if mode == "inertial":
            q_cmd, w_cmd, a_cmd = st.target_q_mci_to_body, (0.0,) * 3, (0.0,) * 3
        else:
            while len(st.segments) > 1 and st.segments[0].done(t):
                st.segments.pop(0)
            q_cmd, w_cmd, a_cmd = st.segments[0].command(t)
        tau, e, ang, rate = track(kn.q_mci_to_body, kn.omega_body_mci_rad_s, q_cmd, w_cmd, a_cmd, kp, kd, J)
        out = ControlOutput(np.array(tau), np.array(e), ang, np.array(rate))
        if mode == "slew" and len(st.segments) == 1 and st.segments[0].done(t):
            st.mode = st.after
            if st.after == "inertial":
                st.target_q_mci_to_body = tuple(q_cmd)
            st.segments = []
            events.append(Event(k, "INFO", "mode_change", f"mode slew -> {st.mode}: the slew ended "
                                f"({np.degrees(ang):.4f} deg from the target)"))
        return out

    def _run(self, k: int, tc, kn: Knowledge, h) -> list:
        """A telecommand at step ``k``: its effect, and the events that say so."""
        from .guidance import Slew, join_nadir, leave_nadir
        m = self.modes
        st = m.state
        why = m.check(tc, self.unload_reason(h) if tc.command == "unload" else "")
        if not why and tc.command == "fdir" and self.fdir is None:
            why = "refused: no wheel FDIR (fdir.yaml)"
        if not why and kn.q_lvlh_to_body is None and tc.key not in ("set_mode:safe", "fdir"):
            why = "refused: no attitude estimate yet (no star tracker solution)"
        if not why and tc.command not in ("fdir", "unload") and tc.key != "set_mode:safe" and (
                kn.q_mci_to_lvlh is None or kn.orbit is None):
            why = "refused: no navigation solution (the orbit's position and velocity)"
        m.counts[1 if why else 0] += 1
        if why:
            return [Event(k, "WARN", "telecommand_refused", f"{tc.text()}: {why}")]
        was = st.mode
        t = k * self.dt
        if tc.command == "fdir":
            self.fdir.enabled = tc.enable
            if not tc.enable:
                self.fdir.reset()
            return [Event(k, "INFO", "fdir_" + ("enabled" if tc.enable else "disabled"),
                          f"FDIR {tc.function} {'enabled' if tc.enable else 'disabled'} by telecommand")]
        if tc.command == "unload":
            self.unloader.law.active = True
            self._unload_from = (self.propellant_kg, 0.0)
            return [Event(k, "INFO", "unloading_started", "wheel off-loading started by telecommand")]
        if tc.key == "set_mode:safe":
            return self._to_safe(k, "telecommand set_mode safe")
        # where the commanded attitude is now, at rest (inertial) or turning with LVLH (nadir)
        lim, n = m.limits, kn.lvlh_rate_rad_s
        if was == "nadir":
            stop = leave_nadir(t, kn.q_mci_to_lvlh, n, lim)
            segs, start, t_start = [stop], stop.end, t + stop.duration_s
        else:                    # inertial: its target; safe: the attitude now (its rates are low)
            segs, t_start = [], t
            start = st.target_q_mci_to_body if was == "inertial" else tuple(kn.q_mci_to_body)
        if tc.key == "set_mode:inertial":
            st.after, detail = "inertial", f"the nadir attitude brought to rest in {segs[0].duration_s:.1f} s"
        elif tc.key == "set_mode:nadir":
            back = join_nadir(t, t_start, start, kn.q_mci_to_lvlh, kn.orbit, lim)
            segs += back
            st.after = "nadir"
            detail = (f"a slew of {np.degrees(back[0].angle_rad):.3f} deg back to nadir and the orbit rate's "
                      f"spin-up, {back[0].duration_s + back[1].duration_s:.1f} s")
        else:                                                     # slew to an inertial target
            sl = Slew.plan(t_start, start, tc.target_q_mci_to_body, lim)
            segs.append(sl)
            st.after = "inertial"
            detail = f"a slew of {np.degrees(sl.angle_rad):.3f} deg, {sl.duration_s:.1f} s" + (
                f" after the nadir attitude's {segs[0].duration_s:.1f} s to rest" if was == "nadir" else "")
        st.mode, st.segments = "slew", segs
        return [Event(k, "INFO", "mode_change", f"mode {was} -> slew ({tc.text()}): {detail}")]

    def _to_safe(self, k: int, why: str) -> list:
        if self.modes is None:
            return [Event(k, "ERROR", "safe_mode_unavailable", f"{why}: no safe mode (no modes: modes.yaml)")]
        if self.modes.mode == "safe":
            return []
        if self.modes.can_safe:
            return [Event(k, "ERROR", "safe_mode_unavailable", f"{why}: no safe mode ({self.modes.can_safe})")]
        st = self.modes.state
        was, st.mode, st.segments = st.mode, "safe", []
        self.safe.reset()
        self.unloader.law.active = False
        return [Event(k, "WARN", "mode_change", f"mode {was} -> safe: {why}")]

    def _safe_step(self, k: int, kn: Knowledge, events: list) -> StepCommand:
        """Sun acquisition on the thrusters; the wheels commanded nothing."""
        was = self.safe.acquired
        tau = self.safe.torque(kn.omega_body_mci_rad_s, self.safe.observe(kn.sun, kn.omega_body_mci_rad_s))
        if self.safe.acquired and not was:
            self.modes.state.sun_acquired = True
            events.append(Event(k, "INFO", "sun_acquired", f"safe mode: the Sun acquired, "
                                f"{np.degrees(self.safe.angle_rad):.2f} deg from the axis"))
        on = self.safe_thrusters.on_times(tau, self.dt)
        self.propellant_kg += float(np.sum(on)) * self._kg_per_s
        alloc = _no_wheel_torque(self.n_wheels)
        if self.fdir is not None:
            self.fdir.commanded(alloc.motor_torque_nm)
        ang = self.safe.angle_rad
        out = ControlOutput(tau, np.zeros(3), float(ang) if ang == ang else 0.0, -np.asarray(kn.omega_body_mci_rad_s))
        return StepCommand(alloc.motor_torque_nm, on, out, alloc, events)

    def _isolated(self, iso: Isolation) -> Event:
        """The isolated wheel commanded no more; the event that says so."""
        self.wheels = without(self.wheels_all, self.fdir.failed)
        name, r, par = self.names[iso.wheel], iso.residual_nms[iso.wheel], self.fdir.params
        why = (f"its tachometer is {r:+.4f} N m s from its commands over {par.window_s:g} s "
               f"(threshold {par.threshold_nms:g} N m s, {par.persistence_s:g} s)")
        if iso.reconfigured:
            return Event(iso.step, "WARN", "fdir_wheel_isolated",
                         f"wheel {name} isolated: {why}; the other {self.n_wheels - len(self.fdir.failed)} "
                         f"wheels take over")
        return Event(iso.step, "ERROR", "fdir_wheel_unrecoverable",
                     f"wheel {name} failed: {why}; the wheels left cannot span the three axes")


def _no_wheel_torque(n: int) -> Allocation:
    """The allocation of a step that commands the wheels nothing (safe mode, standby)."""
    u = np.zeros(n)
    return Allocation(u, np.zeros(3), np.zeros(n, dtype=bool), np.zeros(n, dtype=bool))


class EstimateWatch:
    """``fdir.estimate``: the attitude estimate's 1-sigma error above ``max_sigma_rad`` for
    ``persistence_s`` is a failure (safe mode)."""

    def __init__(self, max_sigma_rad: float, persistence_s: float, dt_s: float):
        self.max_sigma_rad, self.persistence_s = max_sigma_rad, persistence_s
        self.n = int(round(persistence_s / dt_s))
        self.count = 0
        self.tripped = False

    @classmethod
    def from_dict(cls, p: Mapping, dt_s: float) -> "EstimateWatch":
        return cls(number(p, "fdir.estimate.max_sigma_rad", 1e-9, 1.0),
                   number(p, "fdir.estimate.persistence_s", 0.0, 1e5), dt_s)

    def step(self, sigma_rad: float) -> bool:
        """True at the step the persistence is reached (once)."""
        self.count = self.count + 1 if sigma_rad > self.max_sigma_rad else 0
        if self.count > self.n and not self.tripped:
            self.tripped = True
            return True
        return False
