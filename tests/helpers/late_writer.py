"""A node in its own process that publishes ``std_msgs/UInt64`` on ``/drain_test``: 1, 2, ...
every 50 ms until SIGINT (saying ``matched`` when a reader is), then, 0.5 s later, one last message ``999``, waits until its
readers acknowledged it, and leaves (a slow node's last words at a run's end)."""
import signal
import time

import rclpy
from rclpy.duration import Duration
from rclpy.qos import QoSProfile, ReliabilityPolicy
from std_msgs.msg import UInt64

rclpy.init(signal_handler_options=rclpy.signals.SignalHandlerOptions.NO)
stop = []
signal.signal(signal.SIGINT, lambda *_: stop.append(1))
node = rclpy.create_node("late_writer")
pub = node.create_publisher(UInt64, "/drain_test", QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE))
k, told = 0, False
while not stop:
    k += 1
    pub.publish(UInt64(data=k))
    if not told and pub.get_subscription_count() > 0:
        told = True
        print("matched", flush=True)
    time.sleep(0.05)
time.sleep(0.5)
pub.publish(UInt64(data=999))
pub.wait_for_all_acked(Duration(seconds=2))
print("sent 999", flush=True)
node.destroy_node()
rclpy.shutdown()
