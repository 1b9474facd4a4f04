"""Disturbance node: one ``DisturbanceTorque`` per plant step, from a configured profile.

It answers each plant state (the trigger topic, by default the attitude) with the torque for
that step, the profile value at the step's midpoint. Default profile: the paper's doublet on
the pitch (body Z) wheel, +0.33 N m for 6 s then -0.33 N m for 6 s.
"""
from __future__ import annotations

if __name__ == "__main__":      # launched: a stop during the imports below is kept (nodes.hold_stop_signals)
    from marsis_sim.nodes import hold_stop_signals
    hold_stop_signals()

from marsis_msgs.msg import AttitudeState, DisturbanceTorque
from rclpy.node import Node

from ..physics.epoch import epoch_ns, sim_parts
from ..physics.disturbance import TorqueProfile, sample_time_s
from ..params import require
from .common import STATE_QOS, node_params, exit_now, run, vec3

ROUTE = {"wheels": DisturbanceTorque.ROUTE_WHEELS, "external": DisturbanceTorque.ROUTE_EXTERNAL}


class DisturbanceNode(Node):
    def __init__(self, **node_options):
        super().__init__("disturbance", automatically_declare_parameters_from_overrides=True, **node_options)
        self.exit_code = None
        p = node_params(self)
        self.profile = TorqueProfile.from_dict(p)
        self.dt = require(p, "step_s", 1e-4, 10.0)
        self.epoch = epoch_ns(p.get("epoch_utc"))
        self.route = ROUTE[self.profile.route]
        out = require(p, "topics.output", kind=str, default="/marsis/disturbance")
        trig = require(p, "topics.trigger", kind=str, default="/marsis/attitude")
        self.create_subscription(AttitudeState, trig, self.on_state, STATE_QOS)
        self.pub = self.create_publisher(DisturbanceTorque, out, STATE_QOS)   # last: the start contract
        self.get_logger().info(f"disturbance ready: {self.profile.kind} {self.profile.amplitude_nm} N m "
                               f"from t={self.profile.start_s} s")

    def on_state(self, state: AttitudeState) -> None:
        t = sample_time_s(*sim_parts(state.header.stamp.sec, state.header.stamp.nanosec, self.epoch), self.dt)
        msg = DisturbanceTorque(step=state.step, route=self.route,
                                torque_body_nm=vec3(self.profile.torque_body_nm(t)))
        msg.header.stamp = state.header.stamp
        msg.header.frame_id = "body"
        self.pub.publish(msg)


def main(args=None):
    exit_now(run(DisturbanceNode, args))


if __name__ == "__main__":
    main()
