#!/usr/bin/env python3
"""A minimal attitude controller for the MARSIS plant: copy this directory and make it yours.

It follows docs/reference/controller-interface.md: for every AttitudeState of step k on
/marsis/attitude it publishes one WheelTorqueCommand labelled step k on /marsis/wheel_cmd.
The law is a PD on the attitude relative to LVLH (hold the nominal nadir attitude), with
gains from gains.yaml:

    theta = 2 sign(q_w) q_xyz        small-angle error vector, body axes [rad]
    T     = -Kp theta - Kd omega_body_lvlh     torque wanted on the bus [N m]
    u     = -pinv(A) T               wheel motor torques (a positive motor torque puts
                                     -u a_i on the bus), A = the wheels' spin axes

Run it against the plant and the paper's requirements:

    .venv/bin/marsis sil --controller "python examples/pd_controller/pd_controller.py"

On the sensors Mars Express flew (a ``sensors: flown`` scenario) there is no true attitude to
read: with ``--attitude estimate`` it takes the on-board navigation's estimate
(/marsis/adcs/estimate, which the flight software publishes as the navigation alone in a SIL
run) and commands nothing until it is valid:

    .venv/bin/marsis sil --scenario flown_closed_loop_flex_2pct \
        --controller "python examples/pd_controller/pd_controller.py --attitude estimate"

The law itself is in pd_law.py (no ROS), which a campaign also runs in process
(campaign.yaml here: the same controller in both tiers, to the bit).
"""
import argparse
import pathlib
import signal
import sys

import numpy as np
import rclpy
from marsis_msgs.msg import AttitudeEstimate, AttitudeState, OrbitState, WheelState, WheelTorqueCommand
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import pd_law  # noqa: E402  (beside this file)

# the interface's QoS: reliable, keep-last 1000 (the plant never runs that far ahead), and
# transient-local: a state published before this node was matched to the plant still reaches it
QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000, reliability=ReliabilityPolicy.RELIABLE,
                 durability=DurabilityPolicy.TRANSIENT_LOCAL)


class PdController(Node):
    """``attitude``: ``truth`` (AttitudeState, the ideal sensors) or ``estimate`` (the on-board
    navigation's AttitudeEstimate with the orbit's LVLH rate: the flown sensors)."""

    def __init__(self, kp, kd, attitude="truth"):
        super().__init__("controller")
        self.kp, self.kd = np.asarray(kp, float), np.asarray(kd, float)
        self.axes_pinv = None                  # from the first WheelState
        self.inbox = {}                        # step -> the inputs of that step that have come
        self.needed = {"attitude"} if attitude == "truth" else {"estimate", "orbit"}
        self.create_subscription(WheelState, "/marsis/wheels", self.on_wheels, QOS)
        if attitude == "truth":
            self.create_subscription(AttitudeState, "/marsis/attitude", lambda m: self.on_input("attitude", m), QOS)
        else:
            self.create_subscription(AttitudeEstimate, "/marsis/adcs/estimate",
                                     lambda m: self.on_input("estimate", m), QOS)
            self.create_subscription(OrbitState, "/marsis/orbit", lambda m: self.on_input("orbit", m), QOS)
        # last, once it can answer: the plant starts when it sees this publisher, and a state
        # sent before a subscription above exists is lost (docs/reference/controller-interface.md)
        self.pub = self.create_publisher(WheelTorqueCommand, "/marsis/wheel_cmd", QOS)

    def on_wheels(self, m: WheelState) -> None:
        if self.axes_pinv is None:
            self.axes_pinv = pd_law.axes_pinv([[a.x, a.y, a.z] for a in m.axis_body])
            for step in sorted(self.inbox):
                self.answer(step)

    def on_input(self, key: str, m) -> None:
        self.inbox.setdefault(m.step, {})[key] = m
        self.answer(m.step)

    def answer(self, step: int) -> None:
        box = self.inbox.get(step, {})
        if self.axes_pinv is None or not self.needed <= set(box):
            return
        del self.inbox[step]
        if "attitude" in box:
            m = box["attitude"]
            q, w = m.q_lvlh_to_body, m.omega_body_lvlh_rad_s
            q, w = [q.x, q.y, q.z, q.w], [w.x, w.y, w.z]
        else:
            m = box["estimate"]
            if not m.valid:                    # no attitude yet: command nothing
                q = None
            else:
                e, o = m.q_lvlh_to_body_est, m.omega_body_mci_rad_s_est
                q = [e.x, e.y, e.z, e.w]
                w = pd_law.body_rate_lvlh([o.x, o.y, o.z], q, box["orbit"].lvlh_rate_rad_s)
        n = self.axes_pinv.shape[0]
        u = np.zeros(n) if q is None else pd_law.motor_torques(q, w, self.kp, self.kd, self.axes_pinv)
        cmd = WheelTorqueCommand(step=m.step, motor_torque_nm=[float(x) for x in u])
        cmd.header = m.header                      # stamp of the state it answers
        self.pub.publish(cmd)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--gains", default=str(pathlib.Path(__file__).with_name("gains.yaml")))
    ap.add_argument("--attitude", choices=("truth", "estimate"), default="truth",
                    help="what it controls on: the plant's truth (ideal sensors) or the on-board estimate")
    args, ros_args = ap.parse_known_args()      # the launcher appends --ros-args ...
    g = pd_law.load_gains(args.gains)
    rclpy.init(args=ros_args, signal_handler_options=rclpy.signals.SignalHandlerOptions.NO)
    spin_until_stopped(PdController(g["kp_nm_per_rad"], g["kd_nms_per_rad"], args.attitude))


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
