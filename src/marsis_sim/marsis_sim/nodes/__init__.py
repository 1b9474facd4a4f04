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
}

_held: list[int] = []


def hold_stop_signals() -> None:
    """Keep a SIGINT or SIGTERM that arrives while a launched node still imports and builds
    itself (its own handler is set only after ``rclpy.init``) instead of dying mid-import:
    the node then starts and stops at once through its normal shutdown, so that a recorder
    stopped that early still closes its (empty) bag. Called first by a node module run as
    ``__main__``; :func:`.common.run` takes the held signal over."""
    for s in (signal.SIGINT, signal.SIGTERM):
        signal.signal(s, lambda signum, _frame: _held.append(signum))


def held_stop_signal() -> int | None:
    return _held[0] if _held else None
