"""A playback observer for ``make bench``: receives N messages of one topic (serialized) and
prints their steady-clock receive times [ns], one per line. The steady clock, not the system
clock: on these VMs the system clock is slewed (measured 0.5 % fast against CLOCK_MONOTONIC
during one run), which would read as a rate error of the player.

    python -m benchmarks.observer TOPIC TYPE N
"""
from __future__ import annotations

import sys
import time

import rclpy
import rclpy.signals
from rclpy.node import Node

from marsis_sim.nodes.common import DATA_QOS, message_class


def main(topic: str, type_name: str, n: int) -> None:
    rclpy.init(signal_handler_options=rclpy.signals.SignalHandlerOptions.NO)
    node = Node("observer")
    times: list[int] = []
    node.create_subscription(message_class(type_name), topic, lambda _m: times.append(time.monotonic_ns()),
                             DATA_QOS, raw=True)
    ex = rclpy.executors.SingleThreadedExecutor()
    ex.add_node(node)
    t_end = time.monotonic() + 120
    while len(times) < n and time.monotonic() < t_end:
        ex.spin_once(timeout_sec=0.1)
    print("\n".join(map(str, times)), flush=True)
    node.destroy_node()
    rclpy.shutdown()


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], int(sys.argv[3]))
