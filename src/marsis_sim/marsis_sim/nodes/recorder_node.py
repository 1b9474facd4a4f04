"""Recorder node: every topic of the graph into a rosbag2 MCAP bag directory.

It scans the graph every ``discovery_period_s`` and subscribes (serialized, ``raw=True``) to
each new topic that has a publisher, with the QoS adapted to the offers as rosbag2 does
(reliable if all publishers are, transient-local if all are). Messages are stored as the
CDR bytes received, logged at their step's simulation time (:mod:`..bag.stamps`: the
message's own stamp, else the latest ``/clock``; ``epoch_ns``, from the launcher, is the
mission epoch). It publishes ``RecorderStatus`` (latched): the topics it has matched and how
many messages it has received on ``progress_topic``, which the plant uses for flow control.
On SIGINT or SIGTERM it drains what is still in flight, then closes the bag and writes
metadata.yaml, with the run's record (``run_plan_json`` from the launcher, and the end it
reads from ``run_end_file``; :mod:`..bag.run_record`). A full disk stops it (exit 5) with the
bag closed on every complete message.
"""
from __future__ import annotations

if __name__ == "__main__":      # launched: a stop during the imports below is kept (nodes.hold_stop_signals)
    from marsis_sim.nodes import hold_stop_signals
    hold_stop_signals()

import json
import re
import time
from pathlib import Path

from marsis_msgs.msg import RecorderStatus
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, LivelinessPolicy, QoSProfile, ReliabilityPolicy

from ..bag import run_record
from ..bag.stamps import LogClock, stamp_offset
from ..bag.writer import BagWriter, NoRoomForBag, qos_dict
from ..params import require
from .common import LATCHED_QOS, ROS_NODE_TOPICS, message_class, node_params, exit_now, run

#: at shutdown, once no other process has a writer on a recorded topic: this long without a
#: message (at least one whole wait of the executor) ends the drain
AFTER_WRITERS_QUIET_S = 0.02
#: ... and then, a launcher's run whose end it was not told yet: this long for its word
END_WAIT_S = 0.5

_NAMES = {
    "history": {HistoryPolicy.KEEP_LAST: "keep_last", HistoryPolicy.KEEP_ALL: "keep_all"},
    "reliability": {ReliabilityPolicy.RELIABLE: "reliable", ReliabilityPolicy.BEST_EFFORT: "best_effort"},
    "durability": {DurabilityPolicy.VOLATILE: "volatile", DurabilityPolicy.TRANSIENT_LOCAL: "transient_local"},
    "liveliness": {LivelinessPolicy.AUTOMATIC: "automatic", LivelinessPolicy.MANUAL_BY_TOPIC: "manual_by_topic"},
}


class RecorderNode(Node):
    def __init__(self, **node_options):
        super().__init__("recorder", automatically_declare_parameters_from_overrides=True, **node_options)
        self.exit_code = None
        p = node_params(self)
        plan = require(p, "run_plan_json", kind=str, default="")
        try:
            run = json.loads(plan) if plan else {}
        except ValueError as exc:
            raise ValueError(f"parameter 'run_plan_json' is not JSON: {exc}") from None
        end_file = require(p, "run_end_file", kind=str, default="")
        self.end_file = end_file or None
        epoch = require(p, "epoch_ns", kind=int, default=-1)
        self.clock = LogClock(epoch if epoch >= 0 else None)
        self.stamped: dict[str, int | None] = {}   # topic -> where its type's stamp is (bag.stamps)
        self.bag = BagWriter(require(p, "bag_dir", kind=str), run=run)
        ex = require(p, "exclude_regex", kind=str, default="")
        self.exclude = re.compile(ex) if ex else None
        self.status_topic = require(p, "status_topic", kind=str, default="/marsis/recorder/status")
        self.progress_topic = require(p, "progress_topic", kind=str, default="/marsis/attitude")
        self.every = require(p, "status_every_n", 1, 100000, kind=int, default=20)
        self.drain_quiet_s = require(p, "drain_quiet_s", 0.01, 10.0, default=0.1)
        self.drain_writers_s = require(p, "drain_writers_s", 0.0, 10.0, default=3.0)
        self.subs: dict[str, object] = {}  # the recorded topics' subscriptions
        self.excluded: set[str] = set()     # seen and not recorded (the plant's gate must not wait for them)
        self.progress = 0
        self.last_rx = time.monotonic()
        self.pub = self.create_publisher(RecorderStatus, self.status_topic, LATCHED_QOS)
        # wall-clock timers: with use_sim_time the ROS clock stands still until /clock runs
        wall = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(require(p, "discovery_period_s", 0.001, 10.0, default=0.05), self.discover, clock=wall)
        # often enough that the plant sees the final step confirmed soon after it is logged
        self.create_timer(0.05, self.publish_status, clock=wall)
        # the graph the run had (who published and who read each topic, with what QoS), kept
        # beside the run's logs as launch/graph.json: taken at step 1 and every second
        self.graph: dict[str, dict] = {}
        self.create_timer(1.0, self.snapshot_graph, clock=wall)
        self.get_logger().info(f"recording into {self.bag.dir}")

    def remote_writers(self, local_nodes) -> bool:
        """Whether a node outside this process still publishes on a recorded topic."""
        for topic in self.subs:
            if topic in ROS_NODE_TOPICS:
                continue
            if any(i.node_name not in local_nodes for i in self.get_publishers_info_by_topic(topic)):
                return True
        return False

    def discover(self) -> None:
        changed = False
        for topic, types in self.get_topic_names_and_types():
            if topic in self.subs or topic in self.excluded:
                continue
            if any(part.startswith("_") for part in topic.split("/")):
                self.excluded.add(topic)      # hidden (an action's own topics): not recorded, as rosbag2
                continue
            if self.exclude and self.exclude.search(topic):
                self.excluded.add(topic)
                changed = True
                continue
            infos = self.get_publishers_info_by_topic(topic)
            if not infos:
                continue
            if len(types) != 1:
                self.get_logger().warn(f"topic {topic} has several types {types}; not recorded")
                self.excluded.add(topic)
                changed = True
                continue
            offers = [i.qos_profile for i in infos]
            reliable = all(q.reliability == ReliabilityPolicy.RELIABLE for q in offers)
            latched = all(q.durability == DurabilityPolicy.TRANSIENT_LOCAL for q in offers)
            qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000,
                             reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)
            offered = [qos_dict(_NAMES["history"].get(q.history, "unknown"), q.depth,
                                _NAMES["reliability"].get(q.reliability, "unknown"),
                                _NAMES["durability"].get(q.durability, "unknown"),
                                _NAMES["liveliness"].get(q.liveliness, "unknown"),
                                q.deadline.nanoseconds, q.lifespan.nanoseconds,
                                q.liveliness_lease_duration.nanoseconds) for q in offers]
            try:
                self.bag.add_topic(topic, types[0], offered)
            except NoRoomForBag as exc:
                self.stop_without_room(exc)
                return
            from ..bag.msgdefs import schema_for
            self.stamped[topic] = stamp_offset(schema_for(types[0])[1])
            self.subs[topic] = self.create_subscription(
                message_class(types[0]), topic, lambda data, t=topic: self.on_message(t, data), qos, raw=True)
            changed = True
        if changed:
            self.publish_status()

    def on_message(self, topic: str, data: bytes) -> None:
        # log time: the simulation time of the message's step (bag.stamps). Publish time:
        # rosbag2 Jazzy stores the publisher's source timestamp; this rclpy's EventsExecutor
        # cannot hand out the message info with a raw subscription ("null argument to internal
        # routine"), so it is the recorder's system-clock receive time, which keeps the
        # wall-clock spacing of the messages (command latency, real-time pacing) in the bag
        if self.bag.closed:
            return
        log_ns = self.clock.log_time(topic, data, self.stamped.get(topic),
                                     self.get_clock().now().nanoseconds)
        try:
            self.bag.write(topic, data, log_ns, time.time_ns())
        except NoRoomForBag as exc:
            self.stop_without_room(exc)
            return
        if topic != self.status_topic:      # its own status (every 0.05 s) is not traffic to drain
            self.last_rx = time.monotonic()
        if topic == self.progress_topic:
            self.progress += 1
            if self.progress % self.every == 0:
                self.publish_status()
            if self.progress == 2:
                self.snapshot_graph()

    def snapshot_graph(self) -> None:
        """Add the graph's endpoints now to :attr:`graph` (the union over the run)."""
        def q(info):
            p = info.qos_profile
            return {"reliability": _NAMES["reliability"].get(p.reliability, "unknown"),
                    "durability": _NAMES["durability"].get(p.durability, "unknown"),
                    "history": _NAMES["history"].get(p.history, "unknown"), "depth": p.depth}
        for topic, types in self.get_topic_names_and_types():
            g = self.graph.setdefault(topic, {"type": types[0] if len(types) == 1 else types, "publishers": {},
                                              "subscribers": {}})
            for info in self.get_publishers_info_by_topic(topic):
                g["publishers"].setdefault(info.node_name, q(info))
            for info in self.get_subscriptions_info_by_topic(topic):
                g["subscribers"].setdefault(info.node_name, q(info))

    def write_graph(self) -> None:
        launch = Path(self.bag.dir) / "launch"
        if launch.is_dir() and self.graph:
            try:
                (launch / "graph.json").write_text(json.dumps(self.graph, indent=1, sort_keys=True))
            except OSError:
                pass                      # (a full disk: the bag comes first)

    def stop_without_room(self, exc: NoRoomForBag) -> None:
        """The disk is full: the bag is closed (bag.writer); stop recording and end with exit 5
        and one line that says where and at which step."""
        for sub in self.subs.values():
            self.destroy_subscription(sub)
        self.subs.clear()
        step = max(self.progress - 1, 0)
        self.get_logger().error(f"{exc.strerror} (the disk filled at step {step} of {self.progress_topic})")
        self.exit_code = 5

    def publish_status(self) -> None:
        topics = sorted(t for t, s in self.subs.items() if s.get_publisher_count() > 0)
        msg = RecorderStatus(progress_count=self.progress, progress_topic=self.progress_topic, topics=topics,
                             topic_counts=[self.bag.topics[t].count if t in self.bag.topics else 0
                                           for t in topics], excluded_topics=sorted(self.excluded))
        ns = self.clock.reference_ns       # the simulation time it has seen (bag.stamps)
        ns = self.get_clock().now().nanoseconds if ns is None else ns
        msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(ns, 1_000_000_000)
        self.pub.publish(msg)

    def on_shutdown(self, executor, local_nodes=None) -> None:
        """Drain, then close the bag: take what is in flight while a node of another process
        still publishes on a recorded topic (every node gets its stop at once at a run's end;
        at most ``drain_writers_s``; ``local_nodes``: the names of this process's nodes, None
        when the others are not stopping), then until nothing new came for ``drain_quiet_s``,
        or, once the graph shows every such writer gone (all it sent is then in this process's
        queues), for :data:`AFTER_WRITERS_QUIET_S` (at most 5 s in all)."""
        t0 = time.monotonic()
        gone_at = None
        while True:
            executor.spin_once(timeout_sec=0.02)
            now = time.monotonic()
            if now - t0 > 5.0:
                break
            if local_nodes is not None and gone_at is None and now - t0 < self.drain_writers_s:
                if self.remote_writers(local_nodes):
                    continue
                gone_at = now
            if gone_at is None:
                if now - self.last_rx >= self.drain_quiet_s:
                    break
            elif now - max(self.last_rx, gone_at) >= min(self.drain_quiet_s, AFTER_WRITERS_QUIET_S):
                break
        if self.bag.closed:            # closed already: the disk filled
            return
        # stopped before the launcher said how the run ended (its nodes stop by themselves when
        # the fork server or the launcher dies): its word, if it comes within END_WAIT_S
        t_told = time.monotonic() + END_WAIT_S
        while self.end_file is not None and not Path(self.end_file).exists() and time.monotonic() < t_told:
            executor.spin_once(timeout_sec=0.02)
        self.write_graph()
        self.publish_status()
        self.bag.run = run_record.finish(self.bag.run, self.progress, self.end_file)
        try:
            path = self.bag.close()
        except NoRoomForBag as exc:
            self.stop_without_room(exc)
            return
        n = sum(t.count for t in self.bag.topics.values())
        self.get_logger().info(f"bag closed: {path} ({n} messages, {len(self.bag.topics)} topics; "
                               f"{run_record.describe(self.bag.run) or 'no run record'})")


def main(args=None):
    exit_now(run(RecorderNode, args))


if __name__ == "__main__":
    main()
