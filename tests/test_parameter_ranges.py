"""The physics readers' range rules at their edges (issue #10: moved bounds survived mutation).

Each rule is what the plant, the disturbance node and the pre-flight check apply (one reader
per rule), so a moved bound changes what a user may run. For every bound: the value at it is
accepted, and one just beyond it (1e-6 of its size outward) is rejected with a message that
names the field. Bounds that another rule already implies are not listed here; they are
explained in ``tools/mutation/survivors.yaml``."""
import copy

import numpy as np
import pytest

from marsis_adcs.allocation import WheelConfig
from marsis_adcs.config import ConfigError
from marsis_sim.params import ParameterError
from marsis_sim.physics.disturbance import TorqueProfile
from marsis_sim.physics.orbit import OrbitParams
from marsis_sim.physics.plant_model import PlantModel
from marsis_sim.physics.spacecraft import WheelParams

from conftest import adcs_params, plant_params

PROFILE = {"profile": {"kind": "sine", "axis_body": [0.0, 0.0, 1.0], "amplitude_nm": 0.1,
                       "start_s": 0.0, "frequency_hz": 0.5, "cycles": 2.0}}


RIGID = {"plant.model": "rigid"}      # the same reader, without building the booms' modes


# (which base parameters, reader, dotted key, lower bound, upper bound, index in a vector or None,
#  other keys set so that only this rule decides)
CASES = [
    ("plant", PlantModel, "plant.initial.euler_lvlh_to_body_deg", -180.0, 180.0, 1, RIGID),
    ("plant", PlantModel, "plant.initial.omega_body_lvlh_rad_s", -1.0, 1.0, 2, RIGID),
    ("plant", PlantModel, "plant.t_start_s", -1e7, 1e7, None, RIGID),
    ("orbit", OrbitParams.from_dict, "orbit.periapsis_altitude_m", 1.0, 1e9, None,
     {"orbit.apoapsis_altitude_m": 2e9}),
    ("orbit", OrbitParams.from_dict, "orbit.raan_deg", -360.0, 360.0, None, {}),
    ("orbit", OrbitParams.from_dict, "orbit.arg_periapsis_deg", -360.0, 360.0, None, {}),
    ("orbit", OrbitParams.from_dict, "orbit.inclination_deg", 0.0, 180.0, None, {}),
    ("wheels", WheelParams.from_dict, "wheels.max_momentum_nms", 1e-3, 1e4, None, {}),
    ("profile", TorqueProfile.from_dict, "profile.cycles", 0.0, 1e6, None, {}),
    ("profile", TorqueProfile.from_dict, "profile.frequency_hz", 0.0, 1e3, None, {}),
    ("profile", TorqueProfile.from_dict, "profile.amplitude_nm", -100.0, 100.0, None, {}),
]


def _set(p: dict, key: str, value, index=None):
    node = p
    *path, last = key.split(".")
    for k in path:
        node = node.setdefault(k, {})
    if index is None:
        node[last] = value
    else:
        v = list(node.get(last, [0.0, 0.0, 0.0]))
        v[index] = value
        node[last] = v


def _base(section):
    return copy.deepcopy(PROFILE) if section == "profile" else plant_params()


@pytest.mark.parametrize("section, reader, key, lo, hi, index, others", CASES,
                         ids=[c[2] for c in CASES])
def test_each_bound_accepts_its_edge_and_rejects_beyond(section, reader, key, lo, hi, index, others):
    for bound, outward in ((lo, -1.0), (hi, 1.0)):
        if bound is None:
            continue
        p = _base(section)
        for k, v in others.items():
            _set(p, k, v)
        _set(p, key, bound, index)
        reader(p)                                              # at the bound: accepted
        beyond = bound + outward * 1e-6 * max(1.0, abs(bound))
        _set(p, key, beyond, index)
        with pytest.raises(ParameterError, match=key.replace(".", r"\.")):
            reader(p)


def test_wheel_axes_that_nearly_share_a_plane_are_rejected():
    """Three unit axes with the third tilted 1e-7 rad out of the plane of the other two need
    motor torques ten million times the torque they give out of that plane: the flight
    software's reader rejects them (rank tolerance 1e-6 on the singular values), and accepts
    a tilt of 1e-5 rad."""
    def axes(tilt):
        third = np.array([np.cos(np.pi / 4), np.sin(np.pi / 4), tilt])
        third /= np.linalg.norm(third)
        return [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, *third.tolist()]
    a = adcs_params()
    a["wheels"]["axes_body"] = axes(1e-5)
    WheelConfig.from_dict(a)
    a["wheels"]["axes_body"] = axes(1e-7)
    with pytest.raises(ConfigError, match="wheels.axes_body.*span"):
        WheelConfig.from_dict(a)


def test_an_inertia_or_wheel_list_of_the_wrong_length_is_named():
    """A clear ParameterError naming the field, not a numpy reshape or index error."""
    from marsis_sim.physics.spacecraft import require_inertia
    with pytest.raises(ParameterError, match=r"spacecraft\.inertia_kgm2"):
        require_inertia({"spacecraft": {"inertia_kgm2": [1000.0, 0, 0, 0, 1000.0, 0, 0, 0]}},
                        "spacecraft.inertia_kgm2")
    p = copy.deepcopy(plant_params())
    p["wheels"]["names"] = ["roll", "pitch"]
    with pytest.raises(ParameterError, match=r"parameter 'wheels.names' must name 3 wheels"):
        WheelParams.from_dict(p)
