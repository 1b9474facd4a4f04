"""Fault node: sits between the flight software and the plant and injects the faults of the
scenario (:mod:`marsis_sim.sil.faults`), reproducibly from its seed.

In: the plant's truth attitude (``topics.truth_attitude``) and the controller's commands
(``topics.command``). Out: the attitude the controller sees (``topics.sensed_attitude``,
the standard ``/marsis/attitude``) and the commands the plant receives
(``topics.plant_command``). In lock-step it answers every step exactly once (a dropped or
not-yet-delayed command goes out as a command with no torques: "no command for this step",
which the plant treats as missing); in real time a dropped command is simply not sent. Each
fault applied is an ``Event`` on ``topics.events``.
"""
from __future__ import annotations

if __name__ == "__main__":      # launched: a stop during the imports below is kept (nodes.hold_stop_signals)
    from marsis_sim.nodes import hold_stop_signals
    hold_stop_signals()

import numpy as np
from marsis_msgs.msg import AttitudeState, Event, WheelTorqueCommand
from rclpy.node import Node

from ..params import require
from ..physics.frames import euler_zxy, qmul
from ..sil.faults import FaultPlan
from .common import DATA_QOS, node_params, quat, exit_now, run, to_array, vec3


class FaultNode(Node):
    def __init__(self, **node_options):
        super().__init__("faults", automatically_declare_parameters_from_overrides=True, **node_options)
        self.exit_code = None
        p = node_params(self)
        import json
        self.plan = FaultPlan.from_dict(json.loads(require(p, "faults_json", kind=str, default="{}")))
        tp = lambda name, default: require(p, f"topics.{name}", kind=str, default=default)  # noqa: E731
        self.realtime = require(p, "loop_mode", kind=str, default="lockstep") == "realtime"
        self.pub_att = self.create_publisher(AttitudeState, tp("sensed_attitude", "/marsis/attitude"), DATA_QOS)
        self.pub_cmd = self.create_publisher(WheelTorqueCommand, tp("plant_command", "/marsis/faults/wheel_cmd"),
                                             DATA_QOS)
        self.pub_event = self.create_publisher(Event, tp("events", "/marsis/events"), DATA_QOS)
        self.create_subscription(AttitudeState, tp("truth_attitude", "/marsis/truth/attitude"), self.on_truth,
                                 DATA_QOS)
        self.sub_cmd = self.create_subscription(WheelTorqueCommand, tp("command", "/marsis/wheel_cmd"),
                                                self.on_command, DATA_QOS)
        # The plant's start gate sees only its own endpoints: the hops through this node
        # (sensed state -> controller -> command -> here) are held until they are matched,
        # or a state sent too early is lost and the lock-step waits for its answer forever.
        self.matched = False
        self.held: list = []
        self.create_timer(0.01, self.flush)
        self.history: dict[int, list] = {}
        self.stamps: dict[int, object] = {}
        self.told_delay = False
        self.get_logger().info(f"faults: {self.plan}")

    def on_truth(self, m: AttitudeState) -> None:
        k = int(m.step)
        self.stamps[k] = m.header.stamp
        q = np.array([m.q_lvlh_to_body.x, m.q_lvlh_to_body.y, m.q_lvlh_to_body.z, m.q_lvlh_to_body.w])
        if self.plan.sensor_active:
            qs, dw = self.plan.sensed(k, q, to_array(m.omega_body_mci_rad_s))
            q_ml = qmul(np.array([m.q_mci_to_body.x, m.q_mci_to_body.y, m.q_mci_to_body.z, m.q_mci_to_body.w]),
                        np.array([-q[0], -q[1], -q[2], q[3]]))            # q_mci_to_lvlh
            m.q_lvlh_to_body = quat(qs)
            m.q_mci_to_body = quat(qmul(q_ml, qs))
            m.omega_body_mci_rad_s = vec3(to_array(m.omega_body_mci_rad_s) + dw)
            m.omega_body_lvlh_rad_s = vec3(to_array(m.omega_body_lvlh_rad_s) + dw)
            m.roll_rad, m.pitch_rad, m.yaw_rad = euler_zxy(qs)
        self.held.append(m)
        self.flush()
        if k == 0 and self.plan.delay_steps and not self.told_delay:
            self.told_delay = True
            self.event(k, Event.INFO, "fault_delay", f"commands delayed by {self.plan.delay_steps} steps")

    def hops_matched(self) -> bool:
        att, cmd = self.pub_att.topic_name, self.sub_cmd.topic_name
        n_sub, n_pub = self.count_subscribers(att), self.count_publishers(cmd)
        return (n_sub >= 1 and self.pub_att.get_subscription_count() >= n_sub and
                n_pub >= 1 and self.sub_cmd.get_publisher_count() >= n_pub)

    def flush(self) -> None:
        if not self.held:
            return
        if not self.matched:
            self.matched = self.hops_matched()
            if not self.matched:
                return
        for m in self.held:
            self.pub_att.publish(m)
        self.held.clear()

    def on_command(self, m: WheelTorqueCommand) -> None:
        k = int(m.step)
        self.history[k] = list(m.motor_torque_nm)
        u, fault = self.plan.command_for(k, self.history)
        self.history.pop(k - self.plan.delay_steps - 1, None)
        self.stamps.pop(k - self.plan.delay_steps - 100, None)
        if fault == "drop":
            self.event(k, Event.INFO, "fault_drop", f"command for step {k} dropped")
        elif fault == "corrupt":
            self.event(k, Event.INFO, "fault_corrupt", f"command for step {k} corrupted to {u}")
        if u is None and self.realtime:
            return
        out = WheelTorqueCommand(step=k, motor_torque_nm=[] if u is None else [float(x) for x in u])
        out.header = m.header
        self.pub_cmd.publish(out)

    def event(self, k: int, severity: int, code: str, text: str) -> None:
        e = Event(step=k, severity=severity, source="faults", code=code, text=text)
        if k in self.stamps:
            e.header.stamp = self.stamps[k]
        self.pub_event.publish(e)


def main(args=None):
    exit_now(run(FaultNode, args))


if __name__ == "__main__":
    main()
