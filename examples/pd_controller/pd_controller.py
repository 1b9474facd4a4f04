#!/usr/bin/env python3
"""A minimal attitude controller for the MARSIS plant: copy this directory and make it yours.

It follows docs/controller_interface.md: for every AttitudeState of step k on
/marsis/attitude it publishes one WheelTorqueCommand labelled step k on /marsis/wheel_cmd.
The law is a PD on the attitude relative to LVLH (hold the nominal nadir attitude), with
gains from gains.yaml:

    theta = 2 sign(q_w) q_xyz        small-angle error vector, body axes [rad]
    T     = -Kp theta - Kd omega_body_lvlh     torque wanted on the bus [N m]
    u     = -pinv(A) T               wheel motor torques (a positive motor torque puts
                                     -u a_i on the bus), A = the wheels' spin axes

Run it against the plant and the paper's requirements:

    .venv/bin/marsis sil --controller "python examples/pd_controller/pd_controller.py"
"""
import argparse
import pathlib
import signal

import numpy as np
import rclpy
import yaml
from marsis_msgs.msg import AttitudeState, WheelState, WheelTorqueCommand
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

# the interface's QoS: reliable, keep-last 1000 (the plant never runs that far ahead), and
# transient-local: a state published before this node was matched to the plant still reaches it
QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000, reliability=ReliabilityPolicy.RELIABLE,
                 durability=DurabilityPolicy.TRANSIENT_LOCAL)


class PdController(Node):
    def __init__(self, kp, kd):
        super().__init__("controller")
        self.kp, self.kd = np.asarray(kp, float), np.asarray(kd, float)
        self.axes_pinv = None                  # from the first WheelState
        self.waiting = []                      # attitude messages that came before it
        self.create_subscription(WheelState, "/marsis/wheels", self.on_wheels, QOS)
        self.create_subscription(AttitudeState, "/marsis/attitude", self.on_attitude, QOS)
        # last, once it can answer: the plant starts when it sees this publisher, and a state
        # sent before a subscription above exists is lost (docs/controller_interface.md)
        self.pub = self.create_publisher(WheelTorqueCommand, "/marsis/wheel_cmd", QOS)

    def on_wheels(self, m: WheelState) -> None:
        if self.axes_pinv is None:
            axes = np.array([[a.x, a.y, a.z] for a in m.axis_body]).T       # 3 x N
            self.axes_pinv = np.linalg.pinv(axes)
            for a in self.waiting:
                self.on_attitude(a)
            self.waiting.clear()

    def on_attitude(self, m: AttitudeState) -> None:
        if self.axes_pinv is None:
            self.waiting.append(m)
            return
        q = m.q_lvlh_to_body
        theta = 2.0 * np.sign(q.w or 1.0) * np.array([q.x, q.y, q.z])
        w = m.omega_body_lvlh_rad_s
        torque = -self.kp * theta - self.kd * np.array([w.x, w.y, w.z])
        u = -self.axes_pinv @ torque
        cmd = WheelTorqueCommand(step=m.step, motor_torque_nm=[float(x) for x in u])
        cmd.header = m.header                      # stamp of the state it answers
        self.pub.publish(cmd)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--gains", default=str(pathlib.Path(__file__).with_name("gains.yaml")))
    args, ros_args = ap.parse_known_args()      # the launcher appends --ros-args ...
    g = yaml.safe_load(pathlib.Path(args.gains).read_text())
    rclpy.init(args=ros_args, signal_handler_options=rclpy.signals.SignalHandlerOptions.NO)
    spin_until_stopped(PdController(g["kp_nm_per_rad"], g["kd_nms_per_rad"]))


def spin_until_stopped(node) -> None:
    """Spin ``node`` until SIGINT or SIGTERM, then shut rclpy down (``rclpy.init`` called with
    ``SignalHandlerOptions.NO``). The signal is handled in Python and checked by the loop:
    with rclpy's own handler and ``rclpy.spin``, a stop that arrives just as the plant leaves
    the graph is lost about one time in ten here (measured), and the launcher then has to
    SIGKILL the controller 10 s later."""
    stop = []
    signal.signal(signal.SIGINT, lambda *_: stop.append(1))
    signal.signal(signal.SIGTERM, lambda *_: stop.append(1))
    ex = rclpy.executors.SingleThreadedExecutor()
    ex.add_node(node)
    while not stop:
        ex.spin_once(timeout_sec=0.05)
    ex.shutdown()
    node.destroy_node()
    rclpy.shutdown()


if __name__ == "__main__":
    main()
