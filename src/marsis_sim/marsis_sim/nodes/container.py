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


def link_in_process(nodes: list) -> list[str]:
    """Hand a composed node's publications straight to the composed nodes that take them as
    in-process inputs (a node's ``in_process_inputs``: subscriptions it accepts as calls),
    and drop those subscriptions: the message goes on to the other processes over DDS as
    before, and the composed reader gets the same object at once, in the publisher's callback,
    instead of a delivery through the executor (two per step of the sensors node's inputs,
    on the loop's critical path). The publishing node learns which of its topics are linked
    (``linked_topics``): such a publish runs its reader before it returns. Returns the linked
    topics."""
    publishers = {}
    for n in nodes:
        for pub in n.publishers:
            publishers.setdefault(pub.topic_name, []).append((n, pub))
    linked = []
    for n in nodes:
        for sub in list(getattr(n, "in_process_inputs", ())):
            found = [(owner, pub) for owner, pub in publishers.get(sub.topic_name, []) if owner is not n]
            if len(found) != 1 or found[0][1].msg_type is not sub.msg_type:
                continue                                 # another process publishes it: over DDS
            owner, pub = found[0]
            pub.publish = _tee(pub.publish, sub.callback)
            owner.linked_topics = getattr(owner, "linked_topics", frozenset()) | {sub.topic_name}
            linked.append(f"{sub.topic_name} -> {n.get_name()}")
            n.destroy_subscription(sub)
    return linked


def _tee(publish, callback):
    def both(msg):
        publish(msg)
        callback(msg)
    return both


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
    exit_now(run_nodes(made, [], link=_link))


def _link(nodes: list) -> None:
    linked = link_in_process(nodes)
    if linked:
        print(f"[container] delivered in process: {', '.join(linked)}", flush=True)


if __name__ == "__main__":
    main()
