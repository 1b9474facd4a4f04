"""Bare two-process rclpy ping-pong: the floor of any cross-process lock-step loop.

``python -m benchmarks.pingpong pong`` echoes ``std_msgs/UInt64`` from /ping to /pong;
``python -m benchmarks.pingpong ping N`` sends the next ping when the previous pong
arrives and prints the round-trip rate. Same QoS as the MARSIS nodes; the executor is chosen
by ``MARSIS_EXECUTOR`` (the benchmark uses rclpy's standard one: the experimental
EventsExecutor of this rclpy stalls in the ping role).
"""
from __future__ import annotations

import sys
import time

import rclpy
import rclpy.signals
import rclpy.task
from rclpy.node import Node
from std_msgs.msg import UInt64

from marsis_sim.nodes.common import DATA_QOS, make_executor


def pong():
    rclpy.init(signal_handler_options=rclpy.signals.SignalHandlerOptions.NO)
    node = Node("pong")
    pub = node.create_publisher(UInt64, "/pong", DATA_QOS)
    node.create_subscription(UInt64, "/ping", lambda m: pub.publish(m), DATA_QOS)
    ex = make_executor()
    ex.add_node(node)
    try:
        ex.spin()
    except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
        pass


def ping(n: int):
    rclpy.init(signal_handler_options=rclpy.signals.SignalHandlerOptions.NO)
    node = Node("ping")
    pub = node.create_publisher(UInt64, "/ping", DATA_QOS)
    state = {"k": 0, "t0": None}
    done = rclpy.task.Future()

    def on_pong(m):
        if m.data != state["k"]:
            return
        state["k"] += 1
        if state["k"] == 100:
            state["t0"] = time.perf_counter()
        if state["k"] >= n + 100:
            done.set_result(True)
            return
        pub.publish(UInt64(data=state["k"]))

    sub = node.create_subscription(UInt64, "/pong", on_pong, DATA_QOS)
    gate = {"since": None, "started": False}

    def on_timer():   # start like the plant does: from a timer, once both ends are matched
        if gate["started"]:
            return
        if sub.get_publisher_count() < 1 or pub.get_subscription_count() < 1:
            gate["since"] = None
            return
        gate["since"] = gate["since"] or time.monotonic()
        if time.monotonic() - gate["since"] > 0.3:
            gate["started"] = True
            pub.publish(UInt64(data=0))

    node.create_timer(0.02, on_timer)
    ex = make_executor()
    ex.add_node(node)
    t_end = time.monotonic() + 60
    while not done.done() and time.monotonic() < t_end:
        ex.spin_once(timeout_sec=0.1)
    dt = time.perf_counter() - state["t0"]
    print(f"PINGPONG {n / dt:.1f} round_trips_per_s")


if __name__ == "__main__":
    if sys.argv[1] == "pong":
        pong()
    else:
        ping(int(sys.argv[2]))
