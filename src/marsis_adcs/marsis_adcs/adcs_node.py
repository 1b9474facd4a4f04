"""ADCS node: the flight software's attitude loop, one command per plant step.

Inputs (same step index k): its attitude, wheel tachometers (``WheelState``) and the
navigation solution (``OrbitState``: the LVLH frame, its rate and their derivative). Its
attitude is, by ``navigation.sensors``, ``ideal``: the plant's true ``AttitudeState`` (the
paper's perfect sensors), or ``flown``: its own estimate (:mod:`.navigation`) from the gyro
samples and the star trackers of the step's ``SensorFrame``, published as ``AttitudeEstimate``
after the command. Output: ``WheelTorqueCommand`` for step k and ``AdcsStatus`` (with
``navigation.commands: false``, the navigation alone: the estimate and the status, no
command). An input that is not finite or not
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
from marsis_msgs.msg import (AdcsStatus, AttitudeEstimate, AttitudeState, OrbitState, SensorFrame, WheelState,
                             WheelTorqueCommand)
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from .allocation import WheelConfig, allocate
from .thrusters import Unloader
from .config import ConfigError, from_ros_parameters, number
from .control_law import NadirHoldLaw
from .navigation import AttitudeDetermination, NavigationParams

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


class _NotYet(Exception):
    """No attitude to control yet (flown sensors before the first star tracker solution)."""


class AdcsNode(Node):
    def __init__(self):
        super().__init__("adcs", automatically_declare_parameters_from_overrides=True)
        self.exit_code = None
        p = from_ros_parameters({n: self.get_parameter(n).value
                                 for n in self.list_parameters([], 0).names})
        self.law = NadirHoldLaw.from_dict(p)
        self.wheels = WheelConfig.from_dict(p)
        # wheel off-loading by the thrusters, where the parameters hold them (thrusters.yaml, unloading)
        self.unloader = Unloader(p) if "unloading" in p else None
        self.dt = number(p, "step_s", 1e-4, 10.0)
        topics = p.get("topics", {})
        t = lambda k, d: str(topics.get(k, d))  # noqa: E731
        self.inbox: dict[int, dict] = {}
        mode = (p.get("navigation") or {}).get("sensors", "ideal")
        if mode not in ("ideal", "flown"):
            raise ConfigError(f"parameter 'navigation.sensors' = {mode!r}: allowed ideal, flown")
        self.nav = AttitudeDetermination(NavigationParams.from_dict(p)) if mode == "flown" else None
        self.commands = (p.get("navigation") or {}).get("commands", True)
        if not isinstance(self.commands, bool):
            raise ConfigError(f"parameter 'navigation.commands' = {self.commands!r}: allowed true, false")
        if not self.commands and self.nav is None:
            raise ConfigError("parameter 'navigation.commands' = false: the navigation alone needs the flown "
                              "sensors (navigation.sensors: flown); with the ideal ones there is nothing to estimate")
        self.t0_ns: int | None = None                       # the first step's stamp: the software's clock
        self._est = None                                    # this step's estimate, until commanded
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
        # (the navigation alone publishes no command: the controller that commands does)
        self.pub_cmd = (self.create_publisher(WheelTorqueCommand, t("command", "/marsis/wheel_cmd"), QOS)
                        if self.commands else None)
        self.get_logger().info(f"adcs ready: dt={self.dt} s, {self.wheels.axes_body.shape[1]} wheels")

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
        """``(q_lvlh_to_body, omega_body_mci)`` the law works on: the truth's (ideal) or this
        software's estimate (flown; None before its first star tracker solution)."""
        orb = box["orbit"]
        if self.nav is None:
            a = box["attitude"].q_lvlh_to_body
            return np.array([a.x, a.y, a.z, a.w]), _v(box["attitude"].omega_body_mci_rad_s)
        fr = box["frame"]
        box["gyro"] = self._samples(fr)
        qo = orb.q_mci_to_lvlh
        trk = [(m.tracker, (_ns(m.header.stamp) - self.t0_ns) * 1e-9,
                m.valid, np.array([m.q_mci_to_tracker.x, m.q_mci_to_tracker.y, m.q_mci_to_tracker.z,
                                   m.q_mci_to_tracker.w])) for m in fr.star_trackers]
        e = self.nav.step(box["gyro"], trk, np.array([qo.x, qo.y, qo.z, qo.w]))
        self._est = (step, fr.header.stamp, e)      # published after the command (off the loop's path)
        return (e.q_lvlh_to_body_est, e.omega_body_mci_rad_s_est) if e.valid else None

    def _publish_estimate(self) -> None:
        """This step's estimate as ``AttitudeEstimate`` (once the step's command is out)."""
        if self._est is None:
            return
        step, stamp, e = self._est
        self._est = None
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
        n = self.wheels.axes_body.shape[1]
        st = AdcsStatus(step=step, mode=AdcsStatus.MODE_NADIR_HOLD)
        hdr = box["frame"].header if self.nav is not None else box["attitude"].header
        st.header = hdr
        u = np.zeros(n)
        thrusters: list = []                     # none fired (no off-loading, or no attitude to hold)
        if not self.commands:                   # the on-board navigation alone
            self._estimate(step, box)
            self._publish_estimate()
            st.mode, st.detail = AdcsStatus.MODE_STANDBY, "navigation only (navigation.commands: false)"
            st.torque_limited = [False] * n
            st.momentum_limited = [False] * n
            st.motor_torque_nm = u.tolist()
            self.pub_status.publish(st)
            return
        try:
            known = self._estimate(step, box)
            h = np.asarray(whl.momentum_nms, dtype=float)
            if h.size != n:
                raise ValueError(f"WheelState.momentum_nms has {h.size} wheels, the ADCS is "
                                 f"configured for {n}")
            if known is None:
                raise _NotYet("attitude not yet determined: no valid star tracker measurement yet")
            q, w = known
            out = self.law.compute(q, w, orb.lvlh_rate_rad_s, orb.lvlh_accel_rad_s2)
            if self.unloader is not None:        # the wheels leave out what the thrusters will put on the bus
                on_s, thrust = self.unloader.step(self.wheels.axes_body @ h, self.dt)
                alloc = allocate(self.wheels, out.torque_body_nm - thrust, h, self.dt)
                thrusters = [float(x) for x in on_s]
            else:
                alloc = allocate(self.wheels, out.torque_body_nm, h, self.dt)
            u = alloc.motor_torque_nm
            st.attitude_error_rad = _vec(out.attitude_error_rad)
            st.attitude_error_angle_rad = out.attitude_error_angle_rad
            st.rate_error_rad_s = _vec(out.rate_error_rad_s)
            st.torque_request_body_nm = _vec(out.torque_body_nm)
            st.torque_allocated_body_nm = _vec(alloc.torque_body_nm)
            st.torque_limited = [bool(b) for b in alloc.torque_limited]
            st.momentum_limited = [bool(b) for b in alloc.momentum_limited]
        except _NotYet as exc:
            st.mode, st.detail = AdcsStatus.MODE_STANDBY, str(exc)
            st.torque_limited = [False] * n
            st.momentum_limited = [False] * n
        except ValueError as exc:
            st.mode, st.detail = AdcsStatus.MODE_FAULT, str(exc)
            st.torque_limited = [False] * n
            st.momentum_limited = [False] * n
            self.get_logger().error(f"step {step}: FAULT, zero torque: {exc}")
        cmd = WheelTorqueCommand(step=step, motor_torque_nm=u.tolist(), thruster_on_time_s=thrusters)
        cmd.header = hdr
        st.motor_torque_nm = u.tolist()
        self.pub_cmd.publish(cmd)
        self._publish_estimate()
        self.pub_status.publish(st)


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
