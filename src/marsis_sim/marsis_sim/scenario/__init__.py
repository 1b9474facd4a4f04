"""A scenario as data (no ROS imports): its file's keys with their meanings and defaults
(:mod:`.model`, :data:`~.model.SCENARIO_SCHEMA`), its check before anything runs (:mod:`.check`:
unknown keys, each node's overrides against its parameter files, the nodes' own validators),
and what follows from it (:mod:`.derived`: the run's plan, the plant's parameters, its command
topic). Below the launcher, the SIL harness and the campaigns, which all read scenarios here."""
_WHERE = {"Scenario": "model", "NodeSpec": "model", "SCENARIO_SCHEMA": "model", "SCENARIO_KEYS": "model",
          "LAYOUTS": "model", "MODULES": "model", "NODE_KEYS": "model", "DOMAIN_IDS": "model",
          "check_run_name": "model", "default_command": "model", "check_node": "check",
          "run_plan": "derived", "plant_parameters": "derived", "scene_parameters": "derived",
          "plant_command_topic": "derived", "wheel_capacity_nms": "derived", "TRUTH_ATTITUDE": "derived",
          "PLANT_COMMAND": "derived", "PLANT_PARAMS_FILE": "derived"}
__all__ = list(_WHERE)


def __getattr__(name: str):
    """The names on first use (PEP 562), as :mod:`marsis_sim.launch`'s."""
    if name in _WHERE:
        import importlib
        return getattr(importlib.import_module(f".{_WHERE[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
