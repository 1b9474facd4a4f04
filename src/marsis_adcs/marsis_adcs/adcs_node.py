"""ADCS node: the flight software's attitude loop, one command per plant step.

Inputs (same step index k): its attitude, wheel tachometers (``WheelState``) and the
navigation solution (``OrbitState``: the LVLH frame, its rate and their derivative). Its
attitude is, by ``navigation.sensors``, ``ideal``: the plant's true ``AttitudeState`` (the
paper's perfect sensors), or ``flown``: its own estimate (:mod:`.navigation`) from the gyro
samples and the star trackers of the step's ``SensorFrame``, published as ``AttitudeEstimate``
after the command. Output: ``WheelTorqueCommand`` for step k and ``AdcsStatus`` (with
``navigation.commands: false``, the navigation alone: the estimate and the status, no
command). With ``fdir`` in its parameters (fdir.yaml) it watches its wheels' tachometers
against its commands and isolates a failed wheel (:mod:`.fdir`), an ``Event`` on the run's
events topic saying so. An input that is not finite or not
consistent puts the software in FAULT for that step: zero torque is commanded, the reason is
published in ``AdcsStatus.detail`` and logged; the loop is never left without an answer.
It shares no code with the simulator: only marsis_msgs and the parameter files.
"""
from __future__ import annotations

import ctypes
import gc
import os
import signal
import sys

import numpy as np
import rclpy
from geometry_msgs.msg import Quaternion, Vector3
from marsis_msgs.msg import (AdcsStatus, AttitudeEstimate, AttitudeState, Event, Housekeeping, OrbitState,
                             SensorFrame, WheelState, WheelTorqueCommand)
from marsis_msgs.srv import Telecommand
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from .config import ConfigError, from_ros_parameters, number
from .navigation import AttitudeDetermination, NavigationParams, attitude_sigma
from .software import AttitudeSoftware
from .telecommand_node import SlewActions, telecommand_from_request

# reliable, keep-last 1000, transient-local: the states of a step published before this node
# was matched to their writer still reach it (docs/reference/controller-interface.md, "Starting")
QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000,
                 reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)


def _v(v: Vector3) -> np.ndarray:
    return np.array([v.x, v.y, v.z])


def _vec(a) -> Vector3:
    return Vector3(x=float(a[0]), y=float(a[1]), z=float(a[2]))


def _ns(stamp) -> int:
    """A header stamp in whole nanoseconds."""
    return stamp.sec * 1_000_000_000 + stamp.nanosec


def _quat(q) -> Quaternion:
    return Quaternion(x=float(q[0]), y=float(q[1]), z=float(q[2]), w=float(q[3]))


#: AdcsStatus.mode of each of the software's modes
MODE_CODES = {"standby": AdcsStatus.MODE_STANDBY, "nadir": AdcsStatus.MODE_NADIR_HOLD,
              "fault": AdcsStatus.MODE_FAULT, "safe": AdcsStatus.MODE_SAFE, "inertial": AdcsStatus.MODE_INERTIAL,
              "slew": AdcsStatus.MODE_SLEW}


class _NotYet(Exception):
    """No attitude to control yet (flown sensors before the first star tracker solution)."""


class _Blind(Exception):
    """No attitude estimate, and safe mode commanding on the gyros and sun sensors."""


class AdcsNode(Node):
    def __init__(self):
        super().__init__("adcs", automatically_declare_parameters_from_overrides=True)
        self.exit_code = None
        p = from_ros_parameters({n: self.get_parameter(n).value
                                 for n in self.list_parameters([], 0).names})
        self.dt = number(p, "step_s", 1e-4, 10.0)
        topics = p.get("topics", {})
        t = lambda k, d: str(topics.get(k, d))  # noqa: E731
        self.inbox: dict[int, dict] = {}
        mode = (p.get("navigation") or {}).get("sensors", "ideal")
        if mode not in ("ideal", "flown"):
            raise ConfigError(f"parameter 'navigation.sensors' = {mode!r}: allowed ideal, flown")
        self.nav = AttitudeDetermination(NavigationParams.from_dict(p)) if mode == "flown" else None
        # the control step: the law, the wheels' FDIR (fdir.yaml), the off-loading by the
        # thrusters (thrusters.yaml's unloading) and the modes (modes.yaml), where the parameters
        # hold them (its timeline checked by the scenario's pre-flight, against the run's length)
        self.sw = AttitudeSoftware(p, self.dt, sun_sensors=self.nav is not None)
        self.last_h = None                                  # the last tachometers (an unload's check)
        self.hk_every = max(1, int(round(1.0 / self.dt)))   # housekeeping at 1 Hz
        self.tc_refused = 0                                 # by hand, refused at once
        self.commands = (p.get("navigation") or {}).get("commands", True)
        if not isinstance(self.commands, bool):
            raise ConfigError(f"parameter 'navigation.commands' = {self.commands!r}: allowed true, false")
        if not self.commands and self.nav is None:
            raise ConfigError("parameter 'navigation.commands' = false: the navigation alone needs the flown "
                              "sensors (navigation.sensors: flown); with the ideal ones there is nothing to estimate")
        self.t0_ns: int | None = None                       # the first step's stamp: the software's clock
        self._est = None                                    # this step's estimate, until commanded
        self._last_estimate = None                          # the last one published (housekeeping)
        inputs = [("wheels", WheelState, "/marsis/wheels"), ("orbit", OrbitState, "/marsis/orbit")]
        inputs.append(("frame", SensorFrame, "/marsis/sensors/frame") if self.nav else
                      ("attitude", AttitudeState, "/marsis/attitude"))
        self.needed = len(inputs)
        for key, typ, default in inputs:
            self.create_subscription(typ, t(key if key != "frame" else "sensor_frame", default),
                                     lambda m, k=key: self.on_input(k, m), QOS)
        if self.nav:     # (the gyro samples come in the frame; /marsis/sensors/gyro is for other readers)
            self.pub_est = self.create_publisher(AttitudeEstimate, t("estimate", "/marsis/adcs/estimate"), QOS)
        # the start contract: the command publisher last, once every input is subscribed (the
        # plant starts when it sees it; a state sent before a subscription exists is lost)
        self.pub_status = self.create_publisher(AdcsStatus, t("status", "/marsis/adcs/status"), QOS)
        self.pub_event = self.create_publisher(Event, t("events", "/marsis/events"), QOS)
        self.pub_hk = self.create_publisher(Housekeeping, t("housekeeping", "/marsis/adcs/housekeeping"), QOS)
        self.create_service(Telecommand, t("telecommand", "/marsis/adcs/telecommand"), self.on_telecommand)
        self.slews = SlewActions(self, t("slew_action", "/marsis/adcs/slew")) if self.sw.modes is not None else None
        # (the navigation alone publishes no command: the controller that commands does)
        self.pub_cmd = (self.create_publisher(WheelTorqueCommand, t("command", "/marsis/wheel_cmd"), QOS)
                        if self.commands else None)
        self.get_logger().info(f"adcs ready: dt={self.dt} s, {self.sw.n_wheels} wheels"
                               + (", wheel FDIR" if self.sw.fdir is not None else ""))

    def on_input(self, key: str, msg) -> None:
        box = self.inbox.setdefault(msg.step, {})
        box[key] = msg
        self._answer(msg.step)

    def _samples(self, frame: SensorFrame) -> list:
        """The gyro samples of a frame's period ``(t_s, rate)``, on the software's clock."""
        end = _ns(frame.header.stamp)
        if self.t0_ns is None:
            self.t0_ns = end - int(round(frame.step * self.dt * 1e9))     # the clock of step 0
        r = frame.gyro_rate_rad_s
        if len(frame.gyro_stamp_ns) != frame.gyro_samples or len(r) != 3 * frame.gyro_samples:
            raise ValueError(f"SensorFrame of step {frame.step}: {frame.gyro_samples} gyro samples, "
                             f"{len(frame.gyro_stamp_ns)} stamps and {len(r)} rate components")
        return [((ns - self.t0_ns) * 1e-9, np.array([r[3 * i], r[3 * i + 1], r[3 * i + 2]]))
                for i, ns in enumerate(frame.gyro_stamp_ns)]

    def _answer(self, step: int) -> None:
        box = self.inbox.get(step)
        if box is None or len(box) < self.needed:
            return
        del self.inbox[step]
        for old in [s for s in self.inbox if s < step]:   # never answered: drop
            del self.inbox[old]
        self.control(step, box)

    def _estimate(self, step: int, box: dict):
        """``(q_lvlh_to_body, omega_body_mci, sun readings, attitude sigma)`` the law works on:
        the truth's (ideal: no sun sensors, no covariance) or this software's estimate (flown;
        None before its first star tracker solution)."""
        orb = box["orbit"]
        if self.nav is None:
            a = box["attitude"].q_lvlh_to_body
            return np.array([a.x, a.y, a.z, a.w]), _v(box["attitude"].omega_body_mci_rad_s), [], float("nan")
        fr = box["frame"]
        box["gyro"] = self._samples(fr)
        qo = orb.q_mci_to_lvlh
        trk = [(m.tracker, (_ns(m.header.stamp) - self.t0_ns) * 1e-9,
                m.valid, np.array([m.q_mci_to_tracker.x, m.q_mci_to_tracker.y, m.q_mci_to_tracker.z,
                                   m.q_mci_to_tracker.w])) for m in fr.star_trackers]
        e = self.nav.step(box["gyro"], trk, np.array([qo.x, qo.y, qo.z, qo.w]))
        self._est = (step, fr.header.stamp, e)      # published after the command (off the loop's path)
        sun = [(m.sensor, (_ns(m.header.stamp) - self.t0_ns) * 1e-9, m.valid,
                np.array([m.sun_body.x, m.sun_body.y, m.sun_body.z]) if m.valid else np.zeros(3))
               for m in fr.sun_sensors]
        box["sun"] = sun
        if not e.valid:
            return None
        box["trackers"] = trk
        return e.q_lvlh_to_body_est, e.omega_body_mci_rad_s_est, sun, attitude_sigma(e.covariance)

    def _publish_estimate(self) -> None:
        """This step's estimate as ``AttitudeEstimate`` (once the step's command is out)."""
        if self._est is None:
            return
        step, stamp, e = self._est
        self._est = None
        self._last_estimate = e
        msg = AttitudeEstimate(step=step, valid=e.valid, star_tracker_nis=e.nis)
        msg.header.stamp, msg.header.frame_id = stamp, "body"
        if e.valid:
            msg.q_mci_to_body_est = _quat(e.q_mci_to_body_est)
            msg.q_lvlh_to_body_est = _quat(e.q_lvlh_to_body_est)
            msg.omega_body_mci_rad_s_est = _vec(e.omega_body_mci_rad_s_est)
            msg.gyro_bias_rad_s_est = _vec(e.gyro_bias_rad_s_est)
            msg.covariance = [float(x) for x in e.covariance.ravel()]
        self.pub_est.publish(msg)

    def control(self, step: int, box: dict) -> None:
        whl, orb = box["wheels"], box["orbit"]
        sw = self.sw
        n = sw.n_wheels
        st = AdcsStatus(step=step, mode=MODE_CODES[sw.mode])
        hdr = box["frame"].header if self.nav is not None else box["attitude"].header
        st.header = hdr
        u = np.zeros(n)
        thrusters: list = []                     # none fired (no off-loading, or no attitude to hold)
        st.torque_limited = [False] * n
        st.momentum_limited = [False] * n
        if not self.commands:                   # the on-board navigation alone
            self._estimate(step, box)
            self._publish_estimate()
            st.mode, st.detail = AdcsStatus.MODE_STANDBY, "navigation only (navigation.commands: false)"
            st.motor_torque_nm = u.tolist()
            self.pub_status.publish(st)
            return
        events = []
        try:
            known = self._estimate(step, box)
            if known is None:
                sw.idle()
                c = sw.step_blind(step, self.nav.raw_rate_body(), whl.momentum_nms, box.get("sun", ())) \
                    if self.nav is not None else None
                if c is not None:                   # the timeline, and safe mode, with no attitude
                    events = c.events
                    u = c.motor_torque_nm
                    if c.thruster_on_time_s is not None:
                        thrusters = [float(x) for x in c.thruster_on_time_s]
                if c is None or c.law is None:
                    raise _NotYet("attitude not yet determined: no valid star tracker measurement yet")
                st.detail = "safe mode on the gyros and sun sensors (no attitude estimate yet)"
                raise _Blind()
            q, w, sun, sigma = known
            qo = orb.q_mci_to_lvlh
            self.last_h = list(whl.momentum_nms)
            r, v = orb.position_mci_m, orb.velocity_mci_m_s
            c = sw.step(step, q, w, orb.lvlh_rate_rad_s, orb.lvlh_accel_rad_s2, whl.momentum_nms,
                        (qo.x, qo.y, qo.z, qo.w), sun, sigma, (r.x, r.y, r.z), (v.x, v.y, v.z),
                        box.get("trackers", ()))
            events = c.events
            u, out, alloc = c.motor_torque_nm, c.law, c.allocation
            if c.thruster_on_time_s is not None:
                thrusters = [float(x) for x in c.thruster_on_time_s]
            st.attitude_error_rad = _vec(out.attitude_error_rad)
            st.attitude_error_angle_rad = out.attitude_error_angle_rad
            st.rate_error_rad_s = _vec(out.rate_error_rad_s)
            st.torque_request_body_nm = _vec(out.torque_body_nm)
            st.torque_allocated_body_nm = _vec(alloc.torque_body_nm)
            st.torque_limited = [bool(b) for b in alloc.torque_limited]
            st.momentum_limited = [bool(b) for b in alloc.momentum_limited]
        except _NotYet as exc:
            st.mode, st.detail = (AdcsStatus.MODE_STANDBY if sw.mode != "safe" else AdcsStatus.MODE_SAFE), str(exc)
        except _Blind:
            st.mode = AdcsStatus.MODE_SAFE
        except ValueError as exc:
            st.mode, st.detail = AdcsStatus.MODE_FAULT, str(exc)
            self.get_logger().error(f"step {step}: FAULT, zero torque: {exc}")
        cmd = WheelTorqueCommand(step=step, motor_torque_nm=u.tolist(), thruster_on_time_s=thrusters)
        cmd.header = hdr
        st.motor_torque_nm = u.tolist()
        st.wheel_in_use = sw.wheels_in_use
        if sw.fdir is not None:
            st.wheel_residual_nms = [float(r) for r in sw.fdir.residual_nms]
        self.pub_cmd.publish(cmd)
        self._publish_estimate()
        self.pub_status.publish(st)
        for e in events:
            self._event(e, hdr)
        changed = any(e.code in ("mode_change", "fdir_wheel_isolated") for e in events)
        if step % self.hk_every == 0 or changed:
            self._housekeeping(step, hdr, whl, st)
        if self.slews is not None:
            self.slews.step(step, hdr, st)

    def _housekeeping(self, step: int, header, whl, st) -> None:
        """The housekeeping of the step (:class:`~marsis_msgs.msg.Housekeeping`)."""
        sw = self.sw
        hk = Housekeeping(step=step, mode=sw.mode, detail=st.detail, wheel_names=list(whl.wheel_names),
                          wheel_speed_rad_s=list(whl.speed_rad_s), wheel_momentum_nms=list(whl.momentum_nms),
                          wheel_in_use=sw.wheels_in_use, fdir_wheels_enabled=bool(sw.fdir and sw.fdir.enabled),
                          fdir_wheel_residual_nms=[float(r) for r in sw.fdir.residual_nms] if sw.fdir else [],
                          attitude_sigma_rad=float("nan"), unloading=bool(sw.unloader and sw.unloader.active),
                          propellant_used_kg=float(sw.propellant_kg),
                          telecommands_accepted=sw.modes.counts[0] if sw.modes else 0,
                          telecommands_refused=self.tc_refused + (sw.modes.counts[1] if sw.modes else 0))
        hk.header = header
        e = self._last_estimate
        if e is not None and e.valid:
            hk.attitude_sigma_rad = attitude_sigma(e.covariance)
            hk.covariance = [float(x) for x in e.covariance.ravel()]
        self.pub_hk.publish(hk)

    def on_telecommand(self, req, res):
        """A telecommand sent by hand: answered at once (the mode's rules), run at the next step."""
        sw = self.sw
        res.mode = sw.mode
        if sw.modes is None:
            res.accepted, res.reason = False, "this flight software has no modes (modes.yaml is not among its parameters)"
        else:
            try:
                tc = telecommand_from_request(req)
            except ValueError as exc:
                res.accepted, res.reason = False, str(exc)
            else:
                why = sw.unload_reason(self.last_h) if tc.command == "unload" and self.last_h is not None else ""
                a = sw.modes.submit(tc, why)
                res.accepted, res.reason = a.accepted, a.reason
        self.tc_refused += 0 if res.accepted else 1
        if res.accepted:
            self.get_logger().info(f"telecommand {req.command}: accepted")
        else:
            self.get_logger().warn(f"telecommand {req.command}: {res.reason}")
        return res

    def _event(self, e, header) -> None:
        """A software event on the run's events topic (recorded), and in the log."""
        msg = Event(step=e.step, severity=getattr(Event, e.severity), source="adcs", code=e.code, text=e.text)
        msg.header = header
        self.pub_event.publish(msg)
        log, text = self.get_logger(), f"step {e.step}: {e.text}"     # (one call site per severity: rclpy)
        if e.severity == "ERROR":
            log.error(text)
        elif e.severity == "WARN":
            log.warn(text)
        else:
            log.info(text)


def main(args=None):
    rclpy.init(args=args, signal_handler_options=rclpy.signals.SignalHandlerOptions.NO)
    stop = []
    signal.signal(signal.SIGINT, lambda *_: stop.append(1))
    signal.signal(signal.SIGTERM, lambda *_: stop.append(1))
    _exit_if_stuck_after_a_stop()
    code = 0
    node = ex = None
    try:
        node = AdcsNode()
        if os.environ.get("MARSIS_EXECUTOR", "events") == "single":
            ex = rclpy.executors.SingleThreadedExecutor()
        else:   # the C++ events executor: much less overhead per callback
            from rclpy.experimental import EventsExecutor
            ex = EventsExecutor()
        ex.add_node(node)
        while not stop:
            ex.spin_once(timeout_sec=0.02)      # a signal is seen within 20 ms
    except (ConfigError, ValueError) as exc:
        print(f"[FATAL] adcs: {exc}", flush=True)
        code = 2
    finally:
        if node is not None:
            node.destroy_node()
        if ex is not None:
            ex.shutdown()
        if rclpy.ok():
            rclpy.shutdown()
    # the middleware's objects collected (Fast DDS frees its shared memory), stdio flushed,
    # then out without the interpreter's finalisation (0.15-0.2 s of a run's shutdown)
    del node, ex
    gc.collect()
    sys.stdout.flush()
    sys.stderr.flush()
    try:                                    # rcutils logs through C stdio: fflush(NULL)
        ctypes.CDLL(None).fflush(None)
    except (OSError, AttributeError):
        pass
    os._exit(code)


#: how long the stop path may take before the process leaves on its own [s]
STUCK_AFTER_STOP_S = 2.0


def _exit_if_stuck_after_a_stop() -> None:
    """A stop signal ends the process within :data:`STUCK_AFTER_STOP_S` even if the executor
    never returns to Python: rclpy's C++ EventsExecutor was once seen spinning at full CPU
    after a SIGINT here, its Python signal handler never run, until the launcher's SIGKILL
    10 s later. The C-level handler writes to a wakeup pipe whatever the main thread does;
    a daemon thread reading it gives the normal path its time, then leaves (the flight
    software holds nothing to save)."""
    import threading
    import time
    r, w = os.pipe()
    os.set_blocking(w, False)
    try:
        signal.set_wakeup_fd(w, warn_on_full_buffer=False)
    except ValueError:                  # not the main thread (an embedding): no watchdog
        os.close(r)
        os.close(w)
        return

    def watch():
        os.read(r, 1)
        time.sleep(STUCK_AFTER_STOP_S)
        print(f"[WARN] adcs: still stopping {STUCK_AFTER_STOP_S:g} s after the stop signal (the executor did "
              f"not return): leaving", file=sys.stderr, flush=True)
        os._exit(0)
    threading.Thread(target=watch, daemon=True, name="stop-watchdog").start()


if __name__ == "__main__":
    main()
