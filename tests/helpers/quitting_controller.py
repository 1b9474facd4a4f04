"""A test controller that answers the plant for a few steps, then misbehaves.

``--after N --then hang``: stops answering after N steps (the plant must time out).
``--after N --then exit``: exits with status 7 after N steps (the launcher must notice).
``--then nan``: sends a NaN torque at step N (the plant must reject it).
``--then wrong_step``: from step N on, labels each answer with the next step (the plant must
never apply it to the step it is waiting for, and time out).
"""
import argparse
import signal
import sys

import rclpy
from marsis_msgs.msg import AttitudeState, WheelTorqueCommand
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy

ap = argparse.ArgumentParser()
ap.add_argument("--after", type=int, default=50)
ap.add_argument("--then", choices=["hang", "exit", "nan", "wrong_step", "continue"], default="hang")
ap.add_argument("--late-topic", action="store_true", help="publish /late_topic from step --after on")
ap.add_argument("--torque", type=float, default=0.0, help="the pitch-wheel torque of its normal answers [N m]")
args, ros_args = ap.parse_known_args()

rclpy.init(args=ros_args, signal_handler_options=rclpy.signals.SignalHandlerOptions.NO)
node = Node("controller")
qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
pub = node.create_publisher(WheelTorqueCommand, "/marsis/wheel_cmd", qos)
late = {}


def on_state(m: AttitudeState):
    if args.late_topic and m.step >= args.after:
        if "pub" not in late:
            from std_msgs.msg import UInt64
            late["pub"], late["type"] = node.create_publisher(UInt64, "/late_topic", qos), UInt64
        late["pub"].publish(late["type"](data=m.step))
    if m.step >= args.after and args.then != "continue":
        if args.then == "exit":
            sys.exit(7)
        if args.then == "hang":
            return
        if args.then == "wrong_step":
            pub.publish(WheelTorqueCommand(header=m.header, step=m.step + 1, motor_torque_nm=[0.0, 0.0, 0.0]))
            return
        pub.publish(WheelTorqueCommand(header=m.header, step=m.step, motor_torque_nm=[0.0, float("nan"), 0.0]))
        return
    pub.publish(WheelTorqueCommand(header=m.header, step=m.step, motor_torque_nm=[0.0, 0.0, args.torque]))


node.create_subscription(AttitudeState, "/marsis/attitude", on_state, qos)
# signals handled in Python, the loop checking them (as the shipped nodes do): rclpy's own
# handler with rclpy.spin loses a SIGINT/SIGTERM that arrives as the plant's participant
# leaves, about one time in ten here (measured), and the process then never exits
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
