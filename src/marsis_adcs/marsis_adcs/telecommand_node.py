"""The ADCS node's telecommand interfaces (ROS): the Telecommand service's request as a
:class:`~.modes.Telecommand`, and the Slew action (its goal a slew telecommand, its feedback
the slew's progress each control step, its result at the slew's end)."""
from __future__ import annotations

import math

from marsis_msgs.action import Slew
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.task import Future

from .modes import COMMANDS, Telecommand


def telecommand_from_request(req) -> Telecommand:
    """A Telecommand service request as the software's telecommand (ValueError naming the
    field when it is not one)."""
    d: dict = {"command": req.command}
    args = COMMANDS.get(req.command, ())
    if "mode" in args:
        d["mode"] = req.mode
    if "target_q_mci_to_body" in args:
        d["target_q_mci_to_body"] = list(req.target_q_mci_to_body)
    if "function" in args:
        d["function"], d["enable"] = req.function, bool(req.enable)
    return Telecommand.from_dict(d, "telecommand")


class SlewActions:
    """``/marsis/adcs/slew`` (marsis_msgs/action/Slew): a goal is the slew telecommand, checked
    at once by the mode's rules; accepted, it runs at the next step, and each step publishes
    its feedback until the slew ends (result ``reached``) or the mode leaves it."""

    def __init__(self, node, name: str):
        self.node = node
        self.active = None                   # (goal handle, future, started)
        self.server = ActionServer(node, Slew, name, execute_callback=self._execute,
                                   goal_callback=self._goal, cancel_callback=lambda _g: CancelResponse.REJECT)

    def _goal(self, goal) -> GoalResponse:
        try:
            tc = Telecommand.from_dict({"command": "slew", "target_q_mci_to_body": list(goal.target_q_mci_to_body)},
                                       "slew goal")
        except ValueError as exc:
            return self._refuse(str(exc))
        if self.active is not None:
            return self._refuse("a slew goal is running")
        a = self.node.sw.modes.submit(tc)
        return GoalResponse.ACCEPT if a.accepted else self._refuse(a.reason)

    def _refuse(self, why: str) -> GoalResponse:
        self.node.get_logger().warn(f"slew goal refused: {why}")
        self.node.tc_refused += 1
        return GoalResponse.REJECT

    async def _execute(self, handle):
        fut = Future()
        self.active = (handle, fut, False)
        result = await fut
        self.active = None
        handle.succeed() if result.reached else handle.abort()
        return result

    def step(self, step: int, header, status) -> None:
        """After the step's command: the running goal's feedback, or its result."""
        if self.active is None:
            return
        handle, fut, started = self.active
        sw = self.node.sw
        st = sw.modes.state
        if not started:                      # its slew began at this step (or was refused at it)
            started = st.mode == "slew" and st.after == "inertial"
            self.active = (handle, fut, started)
            if not started:
                fut.set_result(Slew.Result(reached=False, final_error_rad=math.nan,
                                           detail="the slew did not start (see /marsis/events)"))
            return
        if st.mode == "slew":
            t = step * sw.dt
            go = [(s.angle_rad - s.profile(t)[0], s.duration_s - max(t - s.t0_s, 0.0)) for s in st.segments]
            handle.publish_feedback(Slew.Feedback(angle_to_go_rad=float(sum(a for a, _ in go)),
                                                  time_to_go_s=float(max(sum(d for _, d in go), 0.0)),
                                                  error_rad=status.attitude_error_angle_rad))
            return
        reached = st.mode == "inertial"
        fut.set_result(Slew.Result(reached=reached, final_error_rad=status.attitude_error_angle_rad,
                                   detail="the slew ended: holding the target" if reached else
                                   f"the slew was cut short: mode {st.mode}"))
