"""The plant model's parameters reach the physics: initial wheel speeds, sub-steps, the
published modal state, the recorded trajectory, wheel and disturbance settings."""
from pathlib import Path

import numpy as np
import pytest

from marsis_sim.params import ParameterError
from marsis_sim.physics.disturbance import TorqueProfile
from marsis_sim.physics.plant_model import PlantModel
from marsis_sim.simulate import simulate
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
    monkeypatch.setattr(cache, "_memory", type(cache._memory)())
    p = plant_params()
    first = PlantModel(p)
    first.prepare(0.1)                                   # builds and saves
    assert len(list((tmp_path / "cache").glob("*.pkl"))) == 1
    cache._memory.clear()                                # the next one reads the disk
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


@pytest.mark.skipif(__import__("platform").machine() != "x86_64", reason="OpenBLAS's x86-64 kernel names")
def test_a_cache_is_never_shared_between_blas_kernels():
    """A model solved with one BLAS kernel differs from one solved with another in its last
    bits, so the cache's key holds the kernel: a cache written on another kind of processor
    (here: the Haswell and Sandybridge kernels, which every x86-64 machine with AVX2 runs)
    is never read, and the same kernel gives the same key in two processes."""
    import os
    import subprocess
    import sys
    code = ("from conftest import plant_params; from marsis_sim.physics.vehicle import cache; "
            "from marsis_sim.physics.vehicle.model import VehicleParams; "
            "print(cache.numerics().split('|')[3], cache.key(VehicleParams.from_dict(plant_params())))")

    def key(core, first=""):
        env = dict(os.environ, OPENBLAS_CORETYPE=core)
        r = subprocess.run([sys.executable, "-c", first + code], env=env, capture_output=True, text=True,
                           cwd=str(Path(__file__).parent), check=True)
        return r.stdout.split()
    (ha, k1), (_, k2), (sb, k3) = key("Haswell"), key("Haswell", "import scipy.linalg; "), key("Sandybridge")
    assert (ha, sb) == ("Haswell", "Sandybridge")
    assert k1 == k2 and k1 != k3            # (scipy's own OpenBLAS loaded or not: the same key)


def test_the_scene_draws_the_cached_plants_vehicle_and_builds_its_own_on_a_miss(tmp_path, monkeypatch):
    """The scene's vehicle (visual.scene.SceneModel) is the plant's cached one (the same
    arrays: its start solves no modes), read from disk in another process; without a cache
    entry it builds one equal to it, to the bit."""
    import numpy as np
    from marsis_sim.physics.plant_model import PlantModel
    from marsis_sim.physics.vehicle import cache
    from marsis_sim.visual.scene import SceneModel
    monkeypatch.setattr(cache, "cache_dir", lambda: tmp_path / "cache")
    monkeypatch.setenv("MARSIS_CACHE", "1")
    monkeypatch.setattr(cache, "_memory", type(cache._memory)())
    p = plant_params()
    missed = SceneModel(p)                               # nothing cached yet: built
    assert not list((tmp_path / "cache").glob("*.pkl"))
    plant = PlantModel(p)
    plant.prepare(0.1)
    assert SceneModel(p).vehicle is plant.sc.vehicle     # this process's memory
    cache._memory.clear()
    from_disk = SceneModel(p).vehicle                    # as the scene's process reads it
    assert from_disk is not plant.sc.vehicle
    for v in (from_disk, missed.vehicle):
        np.testing.assert_array_equal(v.omega_rad_s, plant.sc.vehicle.omega_rad_s)
    eta = np.linspace(-1e-3, 1e-3, missed.n_modes)
    np.testing.assert_array_equal(SceneModel(p)._D @ eta, missed._D @ eta)


def test_the_plant_starts_at_t_start_and_its_defaults_are_the_shipped_values():
    """``plant.t_start_s`` sets the time of step 0 (and so the orbit's phase); a key left out
    takes the default the shipped ``plant.yaml`` states (gravity gradient on, one sub-step,
    t = 0): the same external torque at an oblique attitude, the same start."""
    m = PlantModel(plant_params(plant={"model": "rigid", "t_start_s": 123.0}))
    assert m.t == 123.0 and m.outputs().t_s == 123.0
    np.testing.assert_array_equal(m.outputs().orbit.r_mci_m, m.orbit.sample(123.0).r_mci_m)
    shipped = plant_params(plant={"model": "rigid"})
    bare = plant_params(plant={"model": "rigid"})
    for k in ("gravity_gradient", "substeps", "t_start_s"):
        del bare["plant"][k]
    a, b = PlantModel(shipped), PlantModel(bare)
    q = [0.1, -0.2, 0.3, 0.927]
    assert a.external_torque(0.0, q) == b.external_torque(0.0, q) != (0.0, 0.0, 0.0)
    assert (a.t, a.substeps) == (b.t, b.substeps) == (0.0, 1)


def test_external_torque_is_the_gravity_gradient_plus_the_disturbance_in_every_axis():
    """At an attitude where all three gravity-gradient components are non-zero (the shipped
    rigid bus has equal roll and pitch inertias, so products of inertia are added), the plant's
    external torque equals ``3 mu / r^5 r_b x (J r_b)`` (vector form, written here) plus the
    external disturbance held over the step, axis by axis (measured equal to the last bit; the
    gravity-gradient torques are 1e-5 to 1e-3 N m; tolerance 1e-15 N m)."""
    from marsis_sim.physics.frames import dcm
    J = [1230.86, 12.0, -7.0, 12.0, 341.91, 5.0, -7.0, 5.0, 1230.86]    # with products of inertia
    m = PlantModel(plant_params(plant={"model": "rigid"}, spacecraft={"inertia_kgm2": J}))
    tau_d = np.array([0.01, -0.02, 0.03])
    m.step(0.1, np.zeros(3), None, tau_d)
    q = np.array([0.3, -0.2, 0.4, 0.8]) / np.linalg.norm([0.3, -0.2, 0.4, 0.8])
    r_b = dcm(q).T @ np.array(m.orbit.position_mci(m.t))
    J = m.inertia_kgm2
    gg = 3 * m.mu / np.linalg.norm(r_b)**5 * np.cross(r_b, J @ r_b)
    assert np.all(np.abs(gg) > 1e-6)
    np.testing.assert_allclose(m.external_torque(m.t, q), gg + tau_d, rtol=0, atol=1e-15)


def test_saturation_flags_are_booleans_from_step_0_and_a_rigid_plant_has_no_modes():
    """The flags are booleans before any step too (a float array there turns the whole
    trajectory's flags into floats); the rigid plant publishes no boom and no modal state."""
    for model in ("flexible", "rigid"):
        m = PlantModel(plant_params(plant={"model": model}))
        out = m.outputs()
        assert out.wheel_momentum_saturated.dtype == bool and out.wheel_torque_saturated.dtype == bool
        tr = simulate(m, 0.1, 3)
        assert tr.wheel_momentum_saturated.dtype == bool and tr.wheel_torque_saturated.dtype == bool
    assert out.modal_coordinates.shape == (0,) and out.modal_rates.shape == (0,)
    assert out.boom_tip_deflection_body_m.shape == (0, 3)


def test_prepare_makes_the_sub_step_matrices_ready(monkeypatch):
    """``prepare(dt)`` precomputes the exponential integrator's matrices for the sub-step
    ``dt / substeps`` that stepping uses, so that no step computes a matrix exponential."""
    from marsis_sim.physics.vehicle import dynamics
    m = PlantModel(plant_params(plant={"substeps": 4}))
    m.prepare(0.1)

    def refuse(*_a, **_k):
        raise AssertionError("a step computed a matrix exponential after prepare()")
    monkeypatch.setattr(dynamics, "phi_times", refuse)
    m.step(0.1, np.zeros(3), [0.0, 0.0, 0.1])


def test_a_stuck_wheel_gives_its_momentum_to_the_bus():
    """``plant.wheel_failure`` kind ``stuck``: the bearing stops the wheel relative to the bus
    within the step, whatever the motor is asked (20 rad/s to 4e-3 after one step, the bus's
    own rate change within it; 3e-5 after that); the momentum moves to the bus and the total
    angular momentum in inertial axes is unchanged (no gravity gradient: measured 4.7e-13
    relative, the integrator's error under the 40 N m bearing torque; tolerance 1e-11).
    The other wheels follow their torques."""
    p = plant_params(plant={"gravity_gradient": False, "initial": {"wheel_speed_rad_s": [10.0, -20.0, 30.0]},
                            "wheel_failure": {"wheel": "yaw", "from_s": 0.0, "kind": "stuck"}})
    m = PlantModel(p)
    H0 = m.sc.angular_momentum_mci(m.x)
    for _ in range(5):
        m.step(0.1, np.array([0.01, 0.02, -0.01]))
        assert abs(m.outputs().wheel_speed_rad_s[1]) < 1e-3 * 20.0
    np.testing.assert_allclose(m.sc.angular_momentum_mci(m.x), H0, rtol=0, atol=1e-11 * np.linalg.norm(H0))
    assert m.outputs().wheel_speed_rad_s[0] == pytest.approx(10.0 + 5 * 0.1 * 0.01 / m.wheels.spin_inertia_kgm2, rel=1e-3)


def test_a_rubbing_wheel_slows_as_its_friction_grows_and_never_reverses():
    """``plant.wheel_failure`` kind ``friction``: a bearing friction against the wheel's spin,
    growing at g from ``from_s``: with no motor torque the relative momentum falls as the
    integral of g t, h0 - g t^2 / 2 (sampled at the step's start: the step's mean friction is
    g (t + dt / 2)), the wheel stops and stays stopped (the friction at most stops it within a
    step), and the total angular momentum is unchanged (an internal torque)."""
    g, h0, dt = 0.5, 2.0, 0.1
    p = plant_params(plant={"gravity_gradient": False, "initial": {"wheel_speed_rad_s": [0.0, 0.0, h0 / 0.2]},
                            "wheel_failure": {"wheel": "pitch", "from_s": 0.0, "kind": "friction",
                                              "growth_nm_per_s": g}})
    m = PlantModel(p)
    H0 = m.sc.angular_momentum_mci(m.x)
    h = [m.outputs().wheel_momentum_nms[2]]
    for _ in range(40):
        m.step(dt, np.zeros(3))
        h.append(m.outputs().wheel_momentum_nms[2])
    h = np.array(h)
    t = np.arange(41) * dt
    expect = h0 - g * dt * dt * np.cumsum(np.r_[0.0, np.arange(40)])    # sum of g t_k dt over the steps
    stop = int(np.argmax(expect <= 0.0))
    np.testing.assert_allclose(h[:stop], expect[:stop], rtol=0, atol=2e-3 * h0)   # the bus's rate inside it
    assert 2.7 < t[stop] < 3.0 and np.abs(h[stop + 1:]).max() < 1e-3 * h0 and h.min() > -1e-3 * h0
    np.testing.assert_allclose(m.sc.angular_momentum_mci(m.x), H0, rtol=0, atol=1e-10 * np.linalg.norm(H0))


def test_the_trajectory_carries_the_boom_tips_and_modes_of_every_sample():
    """The in-process trajectory (used by the audit, the report and the tests) holds each
    sample's modal coordinates and the boom tip deflections they give, and the booms move
    under a pitch torque."""
    m = PlantModel(plant_params())
    prof = TorqueProfile.from_dict({"profile": {"kind": "pulse", "axis_body": [0.0, 0.0, 1.0],
                                                "amplitude_nm": 0.33, "start_s": 0.0, "pulse_s": 2.0}})
    tr = simulate(m, 0.1, 40, None, prof)
    n_b = len(m.sc.vehicle.boom_names)
    assert tr.tip_deflection_body_m.shape == (41, n_b, 3)
    assert tr.modal_coordinates.shape == (41, m.sc.n)
    for k in (0, 17, 40):
        np.testing.assert_array_equal(tr.tip_deflection_body_m[k],
                                      m.sc.vehicle.tip_deflection_body_m(tr.modal_coordinates[k]))
    assert np.abs(tr.tip_deflection_body_m[-1]).max() > 1e-4


def test_flexible_initial_state_defaults_to_wheels_and_booms_at_rest():
    """Without wheel speeds or modal coordinates, the wheels turn with the bus (zero relative
    speed) and the booms are undeformed and still."""
    m = PlantModel(plant_params())
    sc = m.sc
    x = sc.initial_state([0.0, 0.0, 0.0, 1.0], [1e-3, -2e-3, 3e-3])
    np.testing.assert_allclose(sc.wheel_speed_rad_s(x), 0.0, atol=1e-15)
    assert np.all(x[sc.eta_slice] == 0.0) and np.all(x[sc.eta_dot_slice] == 0.0)


def test_doublet_and_sine_profiles_at_their_switching_instants():
    """The doublet is +A on [start, start + pulse), -A on [start + pulse, start + 2 pulse),
    then 0; the sine is A sin(2 pi f s) for ``cycles`` periods (here 0.2 Hz, below 1 Hz)."""
    d = TorqueProfile.from_dict({"profile": {"kind": "doublet", "axis_body": [0.0, 0.0, 1.0],
                                             "amplitude_nm": 0.33, "start_s": 10.0, "pulse_s": 5.0}})
    assert [d.magnitude(t) for t in (9.999, 10.0, 14.999, 15.0, 19.999, 20.0)] == \
        [0.0, 0.33, 0.33, -0.33, -0.33, 0.0]
    s = TorqueProfile.from_dict({"profile": {"kind": "sine", "axis_body": [0.0, 0.0, 1.0], "amplitude_nm": 0.1,
                                             "start_s": 1.0, "frequency_hz": 0.2, "cycles": 2.0}})
    assert s.magnitude(2.3) == pytest.approx(0.1 * np.sin(2 * np.pi * 0.2 * 1.3), rel=1e-15)
    assert s.magnitude(10.9) != 0.0 and s.magnitude(11.0) == 0.0


def test_without_an_initial_section_the_plant_starts_at_nadir_hold():
    """The documented defaults of ``plant.initial``: attitude and rate of LVLH, wheels at rest."""
    import copy
    p = copy.deepcopy(plant_params())
    del p["plant"]["initial"]
    out = PlantModel(p).outputs()
    assert np.abs(out.euler_rad).max() < 1e-15
    assert np.abs(out.omega_body_lvlh_rad_s).max() < 1e-15
    assert np.abs(out.wheel_speed_rad_s).max() == 0.0


def test_a_failed_wheels_applied_torque_is_read_only_like_the_others():
    """outputs() hands out views of the limit report: under a wheel failure too they must not
    be writable (a consumer writing into one would change the plant's record of the step)."""
    m = PlantModel(plant_params(plant={"wheel_failure": {"wheel": "yaw", "from_s": 0.0, "kind": "stuck"}}))
    m.step(0.1, np.array([0.01, 0.02, 0.03]))
    out = m.outputs()
    for a in (out.wheel_applied_torque_nm, out.wheel_torque_saturated, out.wheel_momentum_saturated):
        with pytest.raises(ValueError):
            a[0] = 0
