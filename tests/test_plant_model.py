"""The plant model's parameters reach the physics: initial wheel speeds, sub-steps, the
published modal state, the recorded trajectory, wheel and disturbance settings."""
import numpy as np
import pytest

from marsis_sim.params import ParameterError
from marsis_sim.physics.disturbance import TorqueProfile
from marsis_sim.physics.plant_model import PlantModel
from marsis_sim.physics.simulate import simulate
from marsis_sim.physics.spacecraft import WheelParams

from conftest import plant_params


@pytest.mark.parametrize("model", ["flexible", "rigid"])
def test_initial_wheel_speeds_and_the_trajectory_carry_them(model):
    spd = [10.0, -20.0, 30.0]
    m = PlantModel(plant_params(plant={"model": model, "initial": {"wheel_speed_rad_s": spd}}))
    np.testing.assert_allclose(m.outputs().wheel_speed_rad_s, spd, rtol=1e-14)
    tr = simulate(m, 0.1, 5)
    np.testing.assert_allclose(tr.wheel_speed_rad_s[0], spd, rtol=1e-14)
    Js = m.wheels.spin_inertia_kgm2
    np.testing.assert_allclose(tr.wheel_momentum_nms, Js * tr.wheel_speed_rad_s, rtol=1e-14)


def test_substeps_are_taken_and_change_only_the_round_off():
    """``plant.substeps`` is read (4 sub-steps per period) and, the linear part being exact,
    changes the flexible plant's state by round-off and fourth-order terms only (measured
    9e-14 relative over 20 s of a torque doublet; tolerance 1e-10)."""
    runs = {}
    for n in (1, 4):
        m = PlantModel(plant_params(plant={"substeps": n}))
        assert m.substeps == n
        for k in range(200):
            m.step(0.1, np.zeros(3), [0.0, 0.0, 0.33 if 20 <= k < 80 else 0.0])
        runs[n] = m.x
    assert np.abs(runs[4] - runs[1]).max() < 1e-10 * np.abs(runs[1]).max()
    assert np.any(runs[4] != runs[1])          # the sub-steps were taken
    with pytest.raises(ParameterError, match=r"plant.substeps"):
        PlantModel(plant_params(plant={"substeps": 0}))


def test_published_modal_state_is_the_whole_state():
    m = PlantModel(plant_params())
    for _ in range(30):
        m.step(0.1, np.zeros(3), [0.0, 0.0, 0.5])
    out = m.outputs()
    n = m.sc.n
    assert out.modal_coordinates.shape == (n,) and out.modal_rates.shape == (n,)
    np.testing.assert_array_equal(np.concatenate([out.modal_coordinates, out.modal_rates]), m.x[7 + 3:])
    assert not out.omega_body_mci_rad_s.flags.writeable        # views of the state, read-only


def test_wheel_parameters_count_names_and_reject_two_wheels():
    p = plant_params()
    del p["wheels"]["names"]
    assert WheelParams.from_dict(p).names == ("rw0", "rw1", "rw2")
    p["wheels"]["axes_body"] = [1, 0, 0, 0, 1, 0]
    with pytest.raises(ParameterError, match=r"wheels.axes_body.*3 values per wheel"):
        WheelParams.from_dict(p)


def test_disturbance_route_and_axis_are_read():
    base = {"kind": "pulse", "axis_body": [0.0, 0.6, 0.8], "amplitude_nm": 0.1, "start_s": 0.0,
            "pulse_s": 1.0}
    assert TorqueProfile.from_dict({"profile": {**base, "route": "external"}}).route == "external"
    assert TorqueProfile.from_dict({"profile": base}).route == "wheels"
    np.testing.assert_allclose(TorqueProfile.from_dict({"profile": base}).torque_body_nm(0.5), [0, 0.06, 0.08])
    with pytest.raises(ParameterError, match="unit vector"):
        TorqueProfile.from_dict({"profile": {**base, "axis_body": [0.0, 0.6, 0.9]}})


def test_a_cached_vehicle_steps_bit_for_bit_as_a_fresh_one(tmp_path, monkeypatch):
    """The disk cache of the flexible model (issue #7's start-up cost): the second plant of the
    same parameters loads its modes and stage matrices and steps exactly as one built fresh;
    other parameters are another key."""
    import numpy as np
    from marsis_sim.physics.plant_model import PlantModel
    from marsis_sim.physics.vehicle import cache
    monkeypatch.setattr(cache, "cache_dir", lambda: tmp_path / "cache")
    monkeypatch.setenv("MARSIS_CACHE", "1")
    p = plant_params()
    first = PlantModel(p)
    first.prepare(0.1)                                   # builds and saves
    assert len(list((tmp_path / "cache").glob("*.pkl"))) == 1
    cached = PlantModel(p)
    assert 0.1 in cached.sc._steps                       # loaded with its stage matrices
    monkeypatch.setenv("MARSIS_CACHE", "0")
    fresh = PlantModel(p)
    assert 0.1 not in fresh.sc._steps
    for m in (cached, fresh):
        m.prepare(0.1)
        for k in range(50):
            m.step(0.1, np.array([0.0, 0.0, 0.2 if k < 20 else -0.2]))
    np.testing.assert_array_equal(cached.x, fresh.x)
    other = plant_params(vehicle={"damping_ratio": 0.05})
    from marsis_sim.physics.vehicle.model import VehicleParams
    assert cache.key(VehicleParams.from_dict(other)) != cache.key(VehicleParams.from_dict(p))
