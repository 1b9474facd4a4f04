"""The simulator's ROS nodes (thin layers over the libraries): one process each, or several in
one (``nodes.container``)."""
from __future__ import annotations

import signal

#: the simulator's nodes: module and node class (the launcher runs the module as a process;
#: ``nodes.container`` builds the classes in one process, ``layout: composed``)
NODE_CLASSES = {
    "recorder": ("marsis_sim.nodes.recorder_node", "RecorderNode"),
    "plant": ("marsis_sim.nodes.plant_node", "PlantNode"),
    "faults": ("marsis_sim.nodes.fault_node", "FaultNode"),
    "disturbance": ("marsis_sim.nodes.disturbance_node", "DisturbanceNode"),
    "scene": ("marsis_sim.nodes.scene_node", "SceneNode"),
    "sensors": ("marsis_sim.nodes.sensors_node", "SensorsNode"),
}

_held: list[int] = []
NODE_STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)


def hold_stop_signals() -> None:
    """Keep a SIGINT or SIGTERM that arrives while a launched node still imports and builds
    itself (its own handler is set only after ``rclpy.init``) instead of dying mid-import:
    the node then starts and stops at once through its normal shutdown, so that a recorder
    stopped that early still closes its (empty) bag. Called first by a node module run as
    ``__main__``; :func:`.common.run` takes the held signal over. The launcher starts these
    nodes with both signals blocked (a stop in the interpreter's own start, before this runs,
    would kill it silently: seen, a report interrupted as it started a run's recorder left a
    bag directory with no bag): they are unblocked here, and one pending is held."""
    for s in NODE_STOP_SIGNALS:
        signal.signal(s, lambda signum, _frame: _held.append(signum))
    signal.pthread_sigmask(signal.SIG_UNBLOCK, NODE_STOP_SIGNALS)


def held_stop_signal() -> int | None:
    return _held[0] if _held else None
