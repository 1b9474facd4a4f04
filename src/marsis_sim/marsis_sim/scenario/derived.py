"""What follows from a checked scenario (no ROS imports): the run's plan as its bag records it,
the parameters the plant and the scene node get, the plant's command topic, the wheels'
capacity. The launcher, the SIL harness and the campaigns all read a scenario through these."""
from __future__ import annotations

import copy
from typing import TYPE_CHECKING

from ..bag import run_record
from ..params import merged_parameters

if TYPE_CHECKING:                # (the model checks a scenario with what follows from it: no circle)
    from .model import Scenario

#: with faults, the plant's truth and command topics move and the fault node bridges them
TRUTH_ATTITUDE, PLANT_COMMAND = "/marsis/truth/attitude", "/marsis/faults/wheel_cmd"
#: the plant's parameters of a run, beside its bag (``launch/``): its vehicle can be rebuilt
PLANT_PARAMS_FILE = "plant.params.yaml"


def run_plan(sc: Scenario) -> dict:
    """The run's plan, as the recorder writes it into the bag (and an in-process run makes it)."""
    from ..physics.vehicle.bus_sets import realism
    return run_record.plan(sc.name, sc.duration_s, sc.step_s, sc.mode,
                           sc.epoch_utc or sc.merged.get("plant", {}).get("epoch_utc"), sc.disturbance_span_s(),
                           TRUTH_ATTITUDE if sc.faults else "/marsis/attitude",
                           realism(sc.merged["plant"]) if "plant" in sc.merged else None)


def plant_parameters(sc: Scenario) -> dict:
    """Every parameter the plant of ``sc`` gets (its files, overrides, the launcher's, a wheel
    failure of the faults): what the plant node builds its model from."""
    p = copy.deepcopy(sc.merged["plant"])
    wf = (sc.faults or {}).get("wheel_failure")
    if wf:
        p.setdefault("plant", {})["wheel_failure"] = wf
    return p


def scene_parameters(sc: Scenario) -> dict:
    """What the launcher gives the scene node: the plant's parameters (the vehicle it draws,
    the orbit its frames follow) and the topic of the plant's state samples."""
    p = plant_parameters(sc)
    topics = p.pop("topics", None) or {}
    p["use_sim_time"] = False
    from ..visual.scene import SceneParams
    every = SceneParams.from_dict(sc.merged.get("scene", {})).every_steps(sc.step_s)
    # the step of a whole run's last sample (samples at steps 0, every, ...): at its stop the
    # scene draws those still on their way until that one came (a loaded machine is late)
    p["scene"] = {"inputs": {"sample": topics.get("sample", "/marsis/state_sample")},
                  "last_sample_step": int(round(sc.duration_s / sc.step_s)) // every * every}
    return p


def plant_command_topic(sc: Scenario) -> str:
    """The topic the plant takes its commands from (the fault node's, with faults)."""
    return PLANT_COMMAND if sc.faults else (sc.merged["plant"].get("topics") or {}).get("command", "/marsis/wheel_cmd")


def wheel_capacity_nms(sc) -> float:
    """The wheels' momentum capacity as the scenario's plant gets it [N m s]."""
    from ..physics.spacecraft import WheelParams
    p = merged_parameters(sc.nodes["plant"].params, "plant", overrides=sc.nodes["plant"].overrides)
    return WheelParams.from_dict(p).max_momentum_nms


def flight_software_parameters(sc: Scenario) -> dict:
    """The shipped flight software's parameters in a scenario: its node's (files and overrides)
    with what the launcher adds (:func:`flight_software_additions`), a copy."""
    from ..params import deep_update
    return deep_update(deep_update({}, sc.merged["adcs"]), flight_software_additions(sc))


def flight_software_additions(sc: Scenario) -> dict:
    """Everything the launcher adds to the flight software's parameters from the scenario (the
    ROS tier and the in-process one alike): the flown sensors' datasheet, the timeline."""
    out = flight_software_flown(sc) if sc.sensors == "flown" else {}
    if sc.telecommands:
        out["timeline"] = timeline_parameters(sc.telecommands)
    return out


def timeline_parameters(telecommands: list) -> dict:
    """The scenario's ``telecommands`` list as the flight software's ``timeline`` parameter: a
    name-keyed mapping (ROS parameters hold no list of mappings), ``tc_000``, ``tc_001``, ..."""
    return {f"tc_{i:03d}": dict(tc) if isinstance(tc, dict) else tc for i, tc in enumerate(telecommands)}


def flight_software_flown(sc: Scenario) -> dict:
    """What the launcher adds to the flight software's parameters when the scenario flies the
    sensors (``sensors: flown``): the mode, and its datasheet, the sensors node's figures."""
    return {"navigation": {"sensors": "flown"},
            "sensors": {k: sc.merged["sensors"][k] for k in ("gyros", "star_trackers")}}
