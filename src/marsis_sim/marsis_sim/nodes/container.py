"""Several simulator nodes in one process: the launcher's ``layout: composed``.

``python -m marsis_sim.nodes.container FILE``: ``FILE`` (YAML, written by the launcher) lists
the nodes, ``nodes: [{name: plant, ros_args: [--ros-args, -r, __node:=plant, --params-file,
...]}, ...]``; each is built with its own arguments (as its own process would get them) and
all spin on one executor (:func:`.common.run_nodes`). Messages between them then stay in the
process (Fast DDS's intra-process delivery) instead of crossing to another process for
every publish and every delivery, which is what bounds the lock-step loop (README, Benchmarks).
Only the simulator's own nodes are composed: the flight software, or a user's controller,
keeps its own process and meets the plant through the topics alone.
"""
from __future__ import annotations

if __name__ == "__main__":      # launched: a stop during the imports below is kept (nodes.hold_stop_signals)
    from marsis_sim.nodes import hold_stop_signals
    hold_stop_signals()

import importlib
import sys
from pathlib import Path

from ..params import ParameterError, load_yaml
from . import NODE_CLASSES
from .common import exit_now, run_nodes


def factories(spec: dict) -> list:
    """One ``() -> Node`` per listed node, in the file's order (the launcher's start order:
    the recorder first, so that its ``on_shutdown`` drains last)."""
    entries = spec.get("nodes") if isinstance(spec, dict) else None
    if not isinstance(entries, list) or not entries:
        raise ParameterError("container file: 'nodes' must be a non-empty list")
    out = []
    for e in entries:
        name = e.get("name") if isinstance(e, dict) else None
        if name not in NODE_CLASSES:
            raise ParameterError(f"container file: node {name!r}: allowed {sorted(NODE_CLASSES)}")
        args = e.get("ros_args")
        if not isinstance(args, list) or not all(isinstance(a, str) for a in args):
            raise ParameterError(f"container file: node {name!r}: 'ros_args' must be a list of strings")
        module, cls = NODE_CLASSES[name]
        node_class = getattr(importlib.import_module(module), cls)
        out.append(lambda c=node_class, a=args: c(cli_args=a, use_global_arguments=False))
    return out


def main(argv: list[str] | None = None) -> None:
    argv = sys.argv[1:] if argv is None else argv
    if len(argv) != 1:
        print("usage: python -m marsis_sim.nodes.container FILE", file=sys.stderr)
        exit_now(2)
    try:
        made = factories(load_yaml(Path(argv[0]), what="container file"))
    except ParameterError as exc:
        print(f"[FATAL] {exc}", flush=True)
        exit_now(2)
    exit_now(run_nodes(made, []))


if __name__ == "__main__":
    main()
