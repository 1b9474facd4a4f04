"""Helpers shared by the simulator's nodes: QoS, parameters, signals, message fields."""
from __future__ import annotations

import gc
import os
import signal
import sys
from typing import Callable, NoReturn

import numpy as np
import rclpy
from builtin_interfaces.msg import Time
from geometry_msgs.msg import Quaternion, Vector3
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from . import held_stop_signal
from ..loop_params import HISTORY_DEPTH
from ..params import nest
from ..physics.epoch import ros_parts

#: Data topics: reliable, deep enough for the recorder's flow-control window. What the
#: simulator publishes is also transient-local (STATE_QOS): a reader that asks for it gets what
#: was published before it was matched. Discovery matches each pair of nodes on its own
#: time, and on a loaded machine a writer may send step 0 before it knows a reader that
#: subscribed long before (seen: a volatile step 0 then never reaches it, and the lock-step
#: waits for ever). The simulator's own readers of the simulator's states ask for it; its
#: readers of the inputs anyone may write (commands, disturbance) stay volatile (DATA_QOS),
#: which matches writers of either kind.
DATA_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=HISTORY_DEPTH,
                      reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.VOLATILE)
STATE_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=HISTORY_DEPTH,
                       reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
#: Samples for observers off the loop (the scene): reliable but volatile and shallow, so that
#: a reader that is slow or late loses samples and never holds the writer.
SAMPLE_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10, reliability=ReliabilityPolicy.RELIABLE,
                        durability=DurabilityPolicy.VOLATILE)
#: Topics every ROS node publishes for itself: not the loop's traffic.
ROS_NODE_TOPICS = ("/rosout", "/parameter_events")
#: Latched status (the last value reaches late joiners).
LATCHED_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                         reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)


class SettledGraph:
    """A start condition that must hold for ``settle_s`` [s] with the ROS graph unchanged (the
    same topics, each with the same numbers of publishers and subscribers). Discovery tells a
    node of another's publishers and subscriptions separately, and a condition met while an
    endpoint is still on its way (a message sent to a reader not yet matched never reaches a
    volatile reader) is not yet met. Call it on a timer with the condition's value."""

    def __init__(self, node: Node, settle_s: float):
        self.node, self.settle_s = node, settle_s
        self.graph, self.since = None, None

    def endpoints(self) -> tuple:
        n = self.node
        return tuple((t, n.count_publishers(t), n.count_subscribers(t))
                     for t, _ in sorted(n.get_topic_names_and_types()))

    def __call__(self, ok: bool, now: float) -> bool:
        """Whether ``ok`` (now) has held, the graph unchanged, for ``settle_s`` until ``now``."""
        graph, self.graph = self.graph, self.endpoints()
        if not ok or graph != self.graph:
            self.since = None
            return False
        self.since = self.since if self.since is not None else now
        return now - self.since >= self.settle_s


def node_params(node: Node) -> dict:
    """All parameters of a node (declared from overrides) as a nested dict."""
    names = node.list_parameters([], 0).names
    return nest({n: node.get_parameter(n).value for n in names})


def stamp(t_s: float, epoch: int = 0) -> Time:
    """builtin_interfaces/Time of simulation time ``t_s`` [s]: the mission epoch [ns] + t."""
    sec, nanosec = ros_parts(t_s, epoch)
    return Time(sec=sec, nanosec=nanosec)


def vec3(v) -> Vector3:
    return Vector3(x=float(v[0]), y=float(v[1]), z=float(v[2]))


def quat(q) -> Quaternion:
    return Quaternion(x=float(q[0]), y=float(q[1]), z=float(q[2]), w=float(q[3]))


def to_array(v: Vector3) -> np.ndarray:
    return np.array([v.x, v.y, v.z])


def message_class(type_name: str):
    """The Python class of ``pkg/msg/Type`` (ImportError or AttributeError if not installed)."""
    import importlib
    pkg, ns, name = type_name.split("/")
    return getattr(importlib.import_module(f"{pkg}.{ns}"), name)


def make_executor():
    """The executor of every MARSIS node: rclpy's C++ EventsExecutor (far less overhead per
    callback than the Python SingleThreadedExecutor), or the latter if
    ``MARSIS_EXECUTOR=single``."""
    import os
    if os.environ.get("MARSIS_EXECUTOR", "events") == "single":
        return rclpy.executors.SingleThreadedExecutor()
    from rclpy.experimental import EventsExecutor
    return EventsExecutor()


def run(node_factory: Callable[[], Node], args=None) -> int:
    """Spin a node until it sets ``exit_code`` or SIGINT/SIGTERM arrives; return the code.

    rclpy's own signal handler is off so that a node can finish cleanly after a signal
    (the recorder drains and closes its bag). ``node.on_shutdown()`` runs if defined.
    """
    return run_nodes([node_factory], args)


def run_nodes(node_factories: list[Callable[[], Node]], args=None,
              link: Callable[[list[Node]], None] | None = None) -> int:
    """:func:`run` for several nodes in one process (``nodes.container``) on one executor:
    until a signal, or until any node sets ``exit_code`` (the first non-zero one is returned).
    The ``on_shutdown`` hooks then run in the reverse of the factories' order (the recorder,
    built first, drains last), even after an error. ``link``: called with the built nodes
    before they spin (the container's in-process deliveries)."""
    rclpy.init(args=args, signal_handler_options=rclpy.signals.SignalHandlerOptions.NO)
    stop = {"sig": None}

    def handler(signum, _frame):
        stop["sig"] = signum

    signal.signal(signal.SIGINT, handler)
    signal.signal(signal.SIGTERM, handler)
    stop["sig"] = held_stop_signal()          # one that came while the process started
    nodes: list[Node] = []
    executor = None
    code = 0

    def codes():
        return [c for c in (getattr(n, "exit_code", None) for n in nodes) if c is not None]
    try:
        for factory in node_factories:
            nodes.append(factory())
        if link is not None:
            link(nodes)
        executor = make_executor()
        for node in nodes:
            executor.add_node(node)
        while stop["sig"] is None and not codes():
            executor.spin_once(timeout_sec=0.02)      # a signal is seen within 20 ms
        code = next((c for c in codes() if c), 0)
    except Exception as exc:  # a clear one-line error, non-zero exit
        import traceback
        traceback.print_exc()
        print(f"[FATAL] {type(exc).__name__}: {exc}", flush=True)
        code = 2
    finally:
        if executor is None and nodes:        # a later node failed to build: the built ones still shut down
            executor = make_executor()
            for node in nodes:
                executor.add_node(node)
        if executor is not None:
            # stopped by a signal, the other processes are stopping too (the launcher stops
            # all at once): the recorder drains while their writers are there; the process
            # ends by itself (its plant finished): they are stopped only after it
            local = {n.get_name() for n in nodes} if stop["sig"] is not None else None
            for node in reversed(nodes):
                if hasattr(node, "on_shutdown"):    # e.g. the recorder closes its bag, even after an error
                    node.on_shutdown(executor, local)
            code = code or next((c for c in codes() if c), 0)   # a failure while shutting down (a full disk)
        for node in nodes:
            node.destroy_node()
        if executor is not None:
            executor.shutdown()
        if rclpy.ok():
            rclpy.shutdown()
    return code


def exit_now(code: int) -> NoReturn:
    """End a node's process with ``code`` after :func:`run` has shut rclpy down: the
    middleware's objects are collected (Fast DDS releases its shared-memory segments then;
    a test checks that a run leaves none behind), stdio is flushed, and ``os._exit`` skips
    the interpreter's finalisation, which costs 0.15-0.2 s per node here (module teardown
    and a fixed 0.1 s sleep in a middleware destructor) and was a third of a run's shutdown."""
    gc.collect()
    sys.stdout.flush()
    sys.stderr.flush()
    _flush_c_stdio()
    os._exit(code)


def _flush_c_stdio() -> None:
    """``fflush(NULL)``: the middleware logs through C stdio, which ``os._exit`` does not flush."""
    import ctypes
    try:
        ctypes.CDLL(None).fflush(None)
    except (OSError, AttributeError):
        pass
