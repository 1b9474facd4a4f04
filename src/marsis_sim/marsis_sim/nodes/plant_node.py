"""Plant node: integrates the truth model and publishes ``/clock`` and the states.

Lock-step mode (default): the plant is the only clock. It publishes the state of step k,
waits until every input the scenario names (``loop.required_inputs``: ``command``,
``disturbance``) has arrived for step k, integrates k -> k+1 and publishes again. A missing
input ends the run after ``loop.input_timeout_s`` with an error naming the topic (exit 3).
Step 0 waits at the start gate for a publisher on every required input (the start contract of
docs/reference/controller-interface.md: a node creates the publisher that answers the plant last, when
it can answer), every endpoint of the graph matched, and the graph unchanged for
``loop.start_settle_s``: a state sent to a reader not yet matched is lost, and the lock-step.
When a recorder is expected (``loop.wait_for_recorder``) the plant also waits for it to
have subscribed to every topic before step 0 and never runs more than
``loop.recorder_window_steps`` ahead of it, so no sample falls out of a bounded DDS history.

Real-time mode: a wall-clock timer steps the model every ``step_s``; the last command is
held, and late and missing commands are counted.

Commands (docs/reference/controller-interface.md): a command with no torques at all is "no command for
this step" (missing). A missing command holds the last valid one; after
``loop.watchdog_missed_commands`` missing in a row the watchdog commands zero until a valid
command comes. An invalid command (wrong size, not finite, beyond
``loop.command_reject_above_nm``) gets ``loop.invalid_command``: ``stop`` the run (exit 4),
command ``zero``, or ``hold`` the last valid command. Every rejection, watchdog action and the
wheel failure is an ``Event`` on ``topics.events``.
"""
from __future__ import annotations

if __name__ == "__main__":      # launched: a stop during the imports below is kept (nodes.hold_stop_signals)
    from marsis_sim.nodes import hold_stop_signals
    hold_stop_signals()

import time

import numpy as np
from marsis_msgs.msg import (AttitudeState, BoomState, DisturbanceTorque, Event, OrbitState, RecorderStatus,
                             StateSample, ThrusterState, WheelState, WheelTorqueCommand)
from geometry_msgs.msg import Point
from rclpy.node import Node
from rosgraph_msgs.msg import Clock

from ..command_gate import CommandGate, RunStopped
from ..loop_params import INPUT_NAMES, LoopParams
from ..physics.epoch import epoch_ns
from ..params import require
from ..physics.plant_model import PlantModel, PlantOutputs
from .common import (DATA_QOS, LATCHED_QOS, ROS_NODE_TOPICS, SAMPLE_QOS, STATE_QOS, SettledGraph, exit_now, node_params,
                     quat, run, stamp, to_array, vec3)



#: how long a plant that stops a run waits for the recorder to have its events [s]
STOP_DRAIN_S = 3.0


class PlantNode(Node):
    def __init__(self, **node_options):
        super().__init__("plant", automatically_declare_parameters_from_overrides=True, **node_options)
        self.exit_code = None
        self.events_sent = 0             # events published: the recorder must have them all before the plant exits
        self.stop_code = None
        p = node_params(self)
        self.model = PlantModel(p)
        lp = LoopParams.from_dict(p)
        self.epoch = epoch_ns(p.get("epoch_utc"))      # ROS time = epoch + simulation time
        self.dt, self.n_steps, self.mode, self.required = lp.dt, lp.n_steps, lp.mode, lp.required
        self.model.prepare(self.dt)
        self.timeout_s = lp.timeout_s
        self.start_timeout_s, self.settle_s = lp.start_timeout_s, lp.settle_s
        self.wait_recorder, self.window = lp.wait_recorder, lp.window
        tp = lambda name, default: require(p, f"topics.{name}", kind=str, default=default)  # noqa: E731
        self.topic = {n: tp(n, f"/marsis/{n}") for n in ("attitude", "wheels", "orbit", "booms")}
        self.topic["command"] = tp("command", "/marsis/wheel_cmd")
        self.topic["disturbance"] = tp("disturbance", "/marsis/disturbance")
        self.topic["recorder_status"] = tp("recorder_status", "/marsis/recorder/status")
        self.topic["events"] = tp("events", "/marsis/events")
        self.topic["sample"] = tp("sample", "/marsis/state_sample")

        self.pub_clock = self.create_publisher(Clock, "/clock", STATE_QOS)
        self.pub_att = self.create_publisher(AttitudeState, self.topic["attitude"], STATE_QOS)
        self.pub_whl = self.create_publisher(WheelState, self.topic["wheels"], STATE_QOS)
        self.pub_orb = self.create_publisher(OrbitState, self.topic["orbit"], STATE_QOS)
        self.pub_boom = self.create_publisher(BoomState, self.topic["booms"], STATE_QOS)
        self.pub_event = self.create_publisher(Event, self.topic["events"], STATE_QOS)
        # every sample_every steps, off the loop: one message instead of four topics taken every step
        self.sample_every, self.wait_sample_reader = lp.sample_every, lp.wait_sample_reader
        self.pub_sample = (self.create_publisher(StateSample, self.topic["sample"], SAMPLE_QOS)
                           if self.sample_every else None)
        self.last_disturbance_nm = None        # over the last step (body axes), None: none
        self.topic["thrusters"] = tp("thrusters", "/marsis/thrusters")
        self.pub_thr = (self.create_publisher(ThrusterState, self.topic["thrusters"], STATE_QOS)
                        if self.model.thrusters is not None else None)
        self.fired = None                       # the last period's pulses and their torque
        self.propellant_kg = 0.0
        self.step_pubs = (self.pub_clock, self.pub_att, self.pub_whl, self.pub_orb, self.pub_boom) + (
            (self.pub_thr,) if self.pub_thr is not None else ())                                       # one per step
        self.commands_gate = CommandGate.from_loop(lp, self.model.n_wheels, self.model.wheels.max_torque_nm,
                                                   self.topic["command"], self.event)
        self.failure_told = False
        self.rt_applied_step = -1
        self.subs = {
            "command": self.create_subscription(WheelTorqueCommand, self.topic["command"],
                                                lambda m: self.on_input("command", m), DATA_QOS),
            "disturbance": self.create_subscription(DisturbanceTorque, self.topic["disturbance"],
                                                    lambda m: self.on_input("disturbance", m), DATA_QOS),
        }
        self.create_subscription(RecorderStatus, self.topic["recorder_status"], self.on_recorder, LATCHED_QOS)
        self.pending = {n: {} for n in INPUT_NAMES}
        self.wrong_step: dict[str, tuple[int, int]] = {}   # input -> (the step it carried, the plant's)
        self.latest = {n: None for n in INPUT_NAMES}
        self.recorder_topics: set[str] = set()
        self.recorder_excluded: set[str] = set()
        self.recorder_progress = 0
        self.k = 0
        self.state = "gating"
        self.gate = SettledGraph(self, self.settle_s)      # open for loop.start_settle_s, graph unchanged
        self.t_created = time.monotonic()
        self.wait_since = time.monotonic()
        self.stats = {"late": 0, "missing": 0, "stale": 0}
        self.wall_start = None
        self.progress_period_s = lp.progress_period_s
        # lock-step: the run is complete once the recorder has every step of each of these
        # (the plant's states and inputs, and the scenario's other per-step topics): every node
        # is still there to resend what the recorder has yet to receive, and is stopped only
        # after it (seen on a loaded machine: the last 26 disturbance torques of a run lost)
        self.step_topics = ([p.topic_name for p in self.step_pubs] + [self.topic[n] for n in self.required] +
                            list(lp.step_topics))
        self.recorder_counts: dict[str, int] = {}
        self.last_progress = 0.0
        self.last_wait_note = 0.0
        self.wheel_names = list(self.model.wheel_names)
        self.create_timer(0.02, self.on_watchdog)
        self.rt_timer = None
        self.get_logger().info(
            f"plant ready: {self.mode}, dt={self.dt} s, {self.n_steps} steps, "
            f"integrator={self.model.integrator}, inputs={list(self.required)}, recorder={'yes' if self.wait_recorder else 'no'}")

    # ---- inputs --------------------------------------------------------------------------
    def on_input(self, name: str, msg) -> None:
        if self.mode == "realtime":
            self.latest[name] = msg
            return
        if msg.step < self.k or self.state != "running":
            self.stats["stale"] += 1
            return
        if msg.step > self.k:
            # no one can answer a state the plant has not published: a wrong step label
            # (e.g. k + 1 for the state of step k). Never applied; told once per input.
            if name not in self.wrong_step:
                self.wrong_step[name] = (int(msg.step), self.k)
                self.event(self.k, Event.WARN, "wrong_step", f"{self.topic[name]}: a message for step {msg.step} "
                           f"came while the plant waits for step {self.k}: each answer carries the step of "
                           f"the state it answers (docs/reference/controller-interface.md); not applied")
            return
        self.pending[name][msg.step] = msg
        self.try_advance()

    def on_recorder(self, msg: RecorderStatus) -> None:
        self.recorder_topics = set(msg.topics)
        self.recorder_excluded = set(msg.excluded_topics)
        self.recorder_progress = int(msg.progress_count)
        for t, n in zip(msg.topics, msg.topic_counts):
            self.recorder_counts[t] = max(int(n), self.recorder_counts.get(t, 0))
        if self.state == "running":
            self.try_advance()
        elif self.state == "draining" and not self.recorder_behind():
            self.finish(0)
        elif self.state == "stopping" and not self.events_behind():
            self.finish(self.stop_code)

    def events_behind(self) -> list[str]:
        """The events the recorder has yet to confirm: ``topic (n of N)``, or none."""
        t = self.topic["events"]
        if not self.wait_recorder or t not in self.recorder_topics or self.recorder_counts.get(t, 0) >= self.events_sent:
            return []
        return [f"{t} ({self.recorder_counts.get(t, 0)} of {self.events_sent})"]

    def recorder_behind(self) -> list[str]:
        """What the recorder has yet to confirm at the end: ``topic (n of N)`` for each topic
        it does not have all steps of (lock-step; in real time only the progress topic)."""
        need = self.n_steps + 1
        if not self.wait_recorder:
            return []
        if self.mode != "lockstep":
            steps = [] if self.recorder_progress >= need else [f"progress ({self.recorder_progress} of {need})"]
        else:
            steps = [f"{t} ({self.recorder_counts.get(t, 0)} of {need})" for t in self.step_topics
                     if t in self.recorder_topics and self.recorder_counts.get(t, 0) < need]
        return steps + self.events_behind()

    def inputs_for(self, k: int):
        """Validated (motor torque, disturbance) for step k, from the pending messages
        (:class:`..command_gate.CommandGate`: the missing-command watchdog and the
        invalid-command policy)."""
        u = np.zeros(self.model.n_wheels)
        d_wheels = d_ext = None
        cmd = self.pending["command"].pop(k, None) if "command" in self.required else None
        if cmd is not None:
            u = self.commands_gate.torque(k, cmd.motor_torque_nm, cmd.step)
        dist = self.pending["disturbance"].pop(k, None) if "disturbance" in self.required else None
        if dist is not None:
            d_wheels, d_ext = self.check_disturbance(dist)
        thr = self.model.thrusters
        on = cmd.thruster_on_time_s if cmd is not None else ()
        if len(on) and thr is None:
            raise ValueError(f"{self.topic['command']} step {cmd.step}: thruster_on_time_s given, and the plant "
                             f"has no thrusters (thrusters.yaml is not among its parameter files)")
        if thr is not None:          # the pulses' torque on the bus, as the in-process loop adds it
            self.fired = thr.fire(np.asarray(on, dtype=float) if len(on) else np.zeros(thr.n), self.dt)
            tau = self.fired[1]
            d_ext = tau if d_ext is None else d_ext + tau
        return u, d_wheels, d_ext

    def event(self, k: int, severity: int, code: str, text: str) -> None:
        e = Event(step=k, severity=severity, source="plant", code=code, text=text)
        e.header.stamp = stamp(self.model.t, self.epoch)
        self.pub_event.publish(e)
        self.events_sent += 1
        log, line = self.get_logger(), f"event {code} at step {k}: {text}"
        if severity == Event.ERROR:        # rclpy: one severity per call site
            log.error(line)
        elif severity == Event.WARN:
            log.warn(line)
        else:
            log.info(line)

    def check_disturbance(self, d: DisturbanceTorque):
        tau = to_array(d.torque_body_nm)
        if not np.all(np.isfinite(tau)):
            raise ValueError(f"{self.topic['disturbance']} step {d.step}: torque_body_nm is not finite: {tau.tolist()}")
        if d.route == DisturbanceTorque.ROUTE_WHEELS:
            return tau, None
        if d.route == DisturbanceTorque.ROUTE_EXTERNAL:
            return None, tau
        raise ValueError(f"{self.topic['disturbance']} step {d.step}: route {d.route} not in "
                         f"{{ROUTE_WHEELS=0, ROUTE_EXTERNAL=1}}")

    # ---- stepping ------------------------------------------------------------------------
    def try_advance(self) -> None:
        while self.state == "running":
            k = self.k
            if any(k not in self.pending[n] for n in self.required):
                return
            if self.wait_recorder and k + 1 - self.recorder_progress >= self.window:
                return
            try:
                u, dw, de = self.inputs_for(k)
            except RunStopped as exc:
                self.stop_on(exc)
                return
            except ValueError as exc:
                self.reject(exc)
                return
            self.advance(u, dw, de)     # at the final step: the answers to it have all arrived

    def advance(self, u: np.ndarray, d_wheels, d_external) -> None:
        """Integrate step k -> k+1 with these inputs and publish, or end the run after the last."""
        if self.k >= self.n_steps:
            self.end_of_run()
            return
        wf = self.model.wheel_failure
        if wf is not None and not self.failure_told and wf.active(self.model.t):
            self.failure_told = True
            self.event(self.k, Event.WARN, "wheel_failure", f"wheel {wf.name} failed ({wf.kind}) at "
                       f"t = {wf.from_s:g} s")
        self.model.step(self.dt, u, d_wheels, d_external)
        d = d_wheels if d_wheels is not None else d_external
        self.last_disturbance_nm = d
        self.k += 1
        self.publish_state()
        now = time.monotonic()
        if now - self.last_progress >= self.progress_period_s:
            # the rate since the last progress line (a run's pace changes: a slow controller,
            # a loaded machine), with three significant digits (0.5 steps/s is not 0)
            k0, t0 = self.progress_mark
            rate = (self.k - k0) / max(now - t0, 1e-9)
            self.last_progress, self.progress_mark = now, (self.k, now)
            lag = f", real-time late={self.stats['late']} missing={self.stats['missing']}" \
                if self.mode == "realtime" else ""
            self.get_logger().info(f"progress: step {self.k}/{self.n_steps}, t={self.k * self.dt:.10g} s, "
                                   f"{rate:.3g} steps/s{lag}")

    def reject(self, exc: Exception) -> None:
        self.event(self.k, Event.ERROR, "invalid_command", f"{exc}; loop.invalid_command = stop: the run stops")
        self.stop_on(exc)

    def stop_on(self, exc: Exception) -> None:
        """Stop the run on a rejected input, once the recorder has the events that say why (a
        writer that leaves takes with it what a reader has yet to receive: seen, a verdict of
        "no command rejected" for a run the plant stopped on a NaN command)."""
        self.get_logger().error(f"rejected input, stopping the run: {exc}")
        self.stop_code = RunStopped.EXIT_STATUS
        if self.events_behind():
            self.state = "stopping"
            self.wait_since = time.monotonic()
        else:
            self.finish(self.stop_code)

    def end_of_run(self) -> None:
        wall = time.monotonic() - self.wall_start
        self.get_logger().info(
            f"run complete: {self.n_steps} steps, {self.n_steps * self.dt:.3f} s simulated in "
            f"{wall:.3f} s wall ({self.n_steps / max(wall, 1e-9):.4g} steps/s); "
            f"late={self.stats['late']} missing={self.stats['missing']} stale={self.stats['stale']}")
        self.state = "draining"
        self.wait_since = time.monotonic()
        if not self.recorder_behind():
            self.finish(0)

    def finish(self, code: int) -> None:
        self.state = "done"
        if self.rt_timer is not None:
            self.rt_timer.cancel()
        self.exit_code = code

    def publish_state(self) -> None:
        """Step k's state, what the loop waits for first: the attitude and the orbit (the sensors
        node's inputs, with the flown sensors), the wheels (the flight software's), then the
        rest. A cross-process publish costs 0.1-0.2 ms here: the order is the loop's path. With
        the sensors node composed beside the plant (its inputs linked in process: its frame is
        measured and sent inside the orbit's publish), the wheels go before the orbit, so that
        the flight software has them when the frame comes."""
        out: PlantOutputs = self.model.outputs()
        k, st = self.k, stamp(out.t_s, self.epoch)
        a = AttitudeState(step=k, q_lvlh_to_body=quat(out.q_lvlh_to_body),
                          q_mci_to_body=quat(out.q_mci_to_body),
                          omega_body_mci_rad_s=vec3(out.omega_body_mci_rad_s),
                          omega_body_lvlh_rad_s=vec3(out.omega_body_lvlh_rad_s),
                          roll_rad=out.euler_rad[0], pitch_rad=out.euler_rad[1], yaw_rad=out.euler_rad[2])
        a.header.stamp, a.header.frame_id = st, "body"
        self.pub_att.publish(a)
        o = out.orbit
        om = OrbitState(step=k, position_mci_m=Point(x=float(o.r_mci_m[0]), y=float(o.r_mci_m[1]),
                                                      z=float(o.r_mci_m[2])),
                        velocity_mci_m_s=vec3(o.v_mci_m_s), true_anomaly_rad=o.true_anomaly_rad,
                        radius_m=o.radius_m, altitude_m=o.radius_m - self.model.orbit.p.mars_radius_m,
                        lvlh_rate_rad_s=o.lvlh_rate_rad_s, lvlh_accel_rad_s2=o.lvlh_accel_rad_s2,
                        q_mci_to_lvlh=quat(o.q_mci_to_lvlh))
        om.header.stamp, om.header.frame_id = st, "mci"
        linked = self.topic["orbit"] in getattr(self, "linked_topics", ())
        if not linked:
            self.pub_orb.publish(om)
        axes = self.model.wheels.axes_body
        w = WheelState(step=k, wheel_names=self.wheel_names,
                       axis_body=[vec3(axes[:, i]) for i in range(axes.shape[1])],
                       speed_rad_s=out.wheel_speed_rad_s.tolist(),
                       momentum_nms=out.wheel_momentum_nms.tolist(),
                       applied_torque_nm=out.wheel_applied_torque_nm.tolist(),
                       torque_saturated=[bool(b) for b in out.wheel_torque_saturated],
                       momentum_saturated=[bool(b) for b in out.wheel_momentum_saturated],
                       momentum_body_nms=vec3(out.wheel_momentum_body_nms))
        w.header.stamp, w.header.frame_id = st, "body"
        self.pub_whl.publish(w)
        if linked:
            self.pub_orb.publish(om)
        self.pub_clock.publish(Clock(clock=st))
        b = BoomState(step=k, boom_names=list(out.boom_names),
                      tip_deflection_body_m=[vec3(v) for v in out.boom_tip_deflection_body_m],
                      modal_coordinates=out.modal_coordinates.tolist(), modal_rates=out.modal_rates.tolist())
        b.header.stamp, b.header.frame_id = st, "body"
        self.pub_boom.publish(b)
        if self.pub_thr is not None:
            thr = self.model.thrusters
            pulses, tau = self.fired if self.fired is not None else (np.zeros(thr.n), np.zeros(3))
            if self.fired is not None:               # (none before step 0's answer)
                self.propellant_kg += thr.propellant_kg(pulses)
            ts = ThrusterState(step=k, thruster_names=list(thr.names), on_time_s=pulses.tolist(),
                               torque_body_nm=tau.tolist(), propellant_used_kg=self.propellant_kg)
            ts.header.stamp, ts.header.frame_id = st, "body"
            self.pub_thr.publish(ts)
        if self.pub_sample is not None and k % self.sample_every == 0:
            sm = StateSample(step=k, q_lvlh_to_body=a.q_lvlh_to_body, modal_coordinates=b.modal_coordinates,
                             wheel_applied_torque_nm=w.applied_torque_nm, disturbance_body_nm=vec3(
                                 (0.0, 0.0, 0.0) if self.last_disturbance_nm is None else self.last_disturbance_nm))
            sm.header.stamp, sm.header.frame_id = st, "body"
            self.pub_sample.publish(sm)
        self.wait_since = time.monotonic()

    # ---- start gate, watchdog, real time -----------------------------------------------
    def gate_blocker(self) -> str | None:
        """Why step 0 cannot be published yet (None: the gate is open)."""
        for n in self.required:
            if self.subs[n].get_publisher_count() < 1:
                return f"no publisher on {self.topic[n]}"
        if self.pub_sample is not None and self.wait_sample_reader and self.pub_sample.get_subscription_count() < 1:
            return f"no reader of {self.topic['sample']} yet (the scene)"
        pubs = self.step_pubs + (self.pub_event,)
        for pub in pubs:   # every subscriber the graph knows of is matched
            if pub.get_subscription_count() < self.count_subscribers(pub.topic_name):
                return f"subscribers of {pub.topic_name} not matched yet"
        for sub in self.subs.values():
            if sub.get_publisher_count() < self.count_publishers(sub.topic_name):
                return f"publishers of {sub.topic_name} not matched yet"
        if self.wait_recorder:
            graph = {t for t, _ in self.get_topic_names_and_types() if self.count_publishers(t) > 0}
            graph -= set(ROS_NODE_TOPICS) | {self.topic["recorder_status"]}
            graph |= {p.topic_name for p in pubs}
            missing = graph - self.recorder_topics - self.recorder_excluded
            if missing:
                return f"recorder not yet subscribed to {sorted(missing)}"
        return None

    def on_watchdog(self) -> None:
        now = time.monotonic()
        if self.state == "gating":
            blocker = self.gate_blocker()
            if self.gate(blocker is None, now):
                self.start()
            elif blocker is not None:
                if now - self.last_wait_note >= 2.0 and now - self.t_created >= 2.0:
                    self.last_wait_note = now          # say what it waits for, every 2 s
                    self.get_logger().info(f"waiting: {blocker} ({now - self.t_created:.0f} s of "
                                           f"loop.start_timeout_s = {self.start_timeout_s:g} s)")
                if now - self.t_created > self.start_timeout_s:
                    self.get_logger().error(
                        f"start gate not open after {self.start_timeout_s} s: {blocker}")
                    self.finish(3)
        elif self.state == "running" and self.mode == "lockstep":
            if now - self.wait_since > self.timeout_s:
                k = self.k
                missing = [self.topic[n] for n in self.required if k not in self.pending[n]]
                what = (f"no message on {', '.join(missing)} for step {k}" if missing else
                        f"the recorder is {k + 1 - self.recorder_progress} steps behind")
                wrong = [f"{self.topic[n]} came for step {s} instead" for n, (s, at) in self.wrong_step.items()
                         if at == k and self.topic[n] in missing]
                if wrong:
                    what += f" ({'; '.join(wrong)}: a wrong step label)"
                self.get_logger().error(f"input timeout after {self.timeout_s} s: {what}; stopping the run")
                self.finish(3)
        elif self.state == "stopping" and now - self.wait_since > STOP_DRAIN_S:
            self.get_logger().error(f"the recorder did not confirm the stop's events within {STOP_DRAIN_S} s: it has "
                                    f"{', '.join(self.events_behind())}; stopping anyway")
            self.finish(self.stop_code)
        elif self.state == "draining" and now - self.wait_since > self.timeout_s:
            self.get_logger().error(f"the recorder did not confirm every step within {self.timeout_s} s: it "
                                    f"has {', '.join(self.recorder_behind())}; stopping anyway")
            self.finish(3)

    def start(self) -> None:
        self.state = "running"
        self.wall_start = time.monotonic()
        self.progress_mark = (0, self.wall_start)
        self.get_logger().info("start gate open: step 0")
        self.publish_state()
        if self.mode == "realtime":
            self.rt_timer = self.create_timer(self.dt, self.on_realtime_tick)

    def on_realtime_tick(self) -> None:
        if self.state != "running":
            return
        k = self.k
        u = np.zeros(self.model.n_wheels)
        dw = de = None
        try:
            cmd = self.latest["command"]
            if "command" in self.required:
                fresh = cmd is not None and cmd.step > self.rt_applied_step
                if cmd is None:
                    self.stats["missing"] += 1
                elif cmd.step != k:
                    self.stats["late"] += 1
                # the freshest command not yet applied (late ones too); none new: missing, and
                # the watchdog counts it
                u = self.commands_gate.torque(k, cmd.motor_torque_nm if fresh else None, cmd.step if fresh else k)
                if fresh:
                    self.rt_applied_step = cmd.step
            dist = self.latest["disturbance"]
            if "disturbance" in self.required and dist is not None:
                dw, de = self.check_disturbance(dist)
        except RunStopped as exc:
            self.stop_on(exc)
            return
        except ValueError as exc:
            self.reject(exc)
            return
        self.advance(u, dw, de)


def main(args=None):
    exit_now(run(PlantNode, args))


if __name__ == "__main__":
    main()
