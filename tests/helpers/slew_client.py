"""A ground station's slew by hand (the telecommand test): on the run's domain, read one
attitude, send the flight software's Slew action a goal ``angle_deg`` about body X from it,
print the feedback's count and the result as JSON. Usage: slew_client.py ANGLE_DEG."""
import json
import math
import sys

import rclpy
from marsis_msgs.action import Slew
from marsis_msgs.msg import AttitudeState
from rclpy.action import ActionClient
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy


def main():
    angle = math.radians(float(sys.argv[1]))
    rclpy.init()
    node = rclpy.create_node("slew_client")
    seen = []
    qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.VOLATILE)
    node.create_subscription(AttitudeState, "/marsis/attitude", seen.append, qos)
    while not seen:
        rclpy.spin_once(node, timeout_sec=0.5)
    q = seen[-1].q_mci_to_body
    a, b, c, d = q.x, q.y, q.z, q.w
    s, w = math.sin(angle / 2), math.cos(angle / 2)
    target = [d * s + w * a, w * b + (c * s), w * c - b * s, w * d - a * s]   # q * (s, 0, 0, w)
    client = ActionClient(node, Slew, "/marsis/adcs/slew")
    client.wait_for_server(timeout_sec=10.0)
    feedback = []
    fut = client.send_goal_async(Slew.Goal(target_q_mci_to_body=target), feedback_callback=feedback.append)
    rclpy.spin_until_future_complete(node, fut, timeout_sec=10.0)
    handle = fut.result()
    out = {"accepted": bool(handle and handle.accepted), "feedback": 0}
    if out["accepted"]:
        res = handle.get_result_async()
        rclpy.spin_until_future_complete(node, res, timeout_sec=60.0)
        r = res.result().result
        out.update(reached=r.reached, final_error_rad=r.final_error_rad, detail=r.detail, feedback=len(feedback),
                   least_time_to_go_s=min(f.feedback.time_to_go_s for f in feedback) if feedback else None,
                   first_time_to_go_s=feedback[0].feedback.time_to_go_s if feedback else None)
    print(json.dumps(out), flush=True)
    node.destroy_node()
    rclpy.shutdown()


if __name__ == "__main__":
    main()
