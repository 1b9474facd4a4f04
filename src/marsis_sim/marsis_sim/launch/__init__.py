"""``marsis launch``: run a scenario with each node as its own OS process.

A scenario YAML (:mod:`marsis_sim.scenario`) names the nodes, their parameter files, the duration, step
and mode, and the output directory (and optionally ``required_inputs``, the plant inputs
lock-step waits for; by default ``command`` when an ``adcs`` or ``controller`` node runs,
``disturbance`` when a disturbance node does). The launcher (:mod:`.run`)

* gives the run its own ``ROS_DOMAIN_ID`` (:mod:`.domain`: a free one, held by a lock file in
  the system temp directory for the whole run) unless told one, and keeps discovery on this
  machine (``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``);
* starts the recorder first, then the plant, then the other nodes, with standard ROS
  arguments (``--ros-args --params-file ...``) and their output in ``<bag>/launch/<node>.log``
  (:mod:`.processes`), each shipped node forked from the node fork server
  (:mod:`.forkserver`: one process that imported numpy, rclpy and the interfaces once; its own
  process all the same; ``node_start: exec`` runs ``python -m <module>`` instead);
* with ``layout: composed`` (or ``marsis launch --layout composed``) runs the simulator's own
  nodes (recorder, plant, faults, disturbance) in one process, ``nodes.container``, with the
  same arguments each (log ``sim.log``; ``<node>.log`` links to it), while the flight software
  and any user node keep their own processes;
* hands the recorder the run's plan and, before it stops the nodes, how the run ended, so
  that the bag records both (:mod:`..bag.run_record`);
* waits for the plant to finish the scenario, then stops every node with SIGINT (the
  recorder last, so it drains and closes the bag), showing progress meanwhile
  (:mod:`.progress`);
* if any node dies first, stops the run, names the node and its exit status, keeps the bag
  and returns non-zero.
"""
_WHERE = {"DOMAIN_IDS": ".domain", "DomainLock": ".domain", "acquire_domain_id": ".domain",
          "_die_with_launcher": ".processes", "ForkServer": ".processes",
          "START_ORDER": ".run", "RunResult": ".run", "run_scenario": ".run", "unique_dir": ".run",
          # what a scenario is: the room below the launcher (marsis_sim.scenario)
          "PLANT_COMMAND": "..scenario.derived", "TRUTH_ATTITUDE": "..scenario.derived",
          "LAYOUTS": "..scenario.model", "MODULES": "..scenario.model", "NODE_KEYS": "..scenario.model",
          "SCENARIO_KEYS": "..scenario.model", "SCENARIO_SCHEMA": "..scenario.model", "NodeSpec": "..scenario.model",
          "Scenario": "..scenario.model", "check_run_name": "..scenario.model",
          "default_command": "..scenario.model"}
__all__ = list(_WHERE)


def __getattr__(name: str):
    """The names on first use (PEP 562): ``marsis launch`` starts the node fork server
    (:mod:`.processes`) before it loads numpy and checks the scenario."""
    if name in _WHERE:
        import importlib
        return getattr(importlib.import_module(_WHERE[name], __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
