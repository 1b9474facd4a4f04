"""The compiled ETDRK4 step (``physics/vehicle/_etdrk4.c``, built by the bootstrap into
ros_ws/install) against its Python reference, ``FlexibleSpacecraft.step`` with the plant's
external torque: the same states to round-off, the same conservation, the same runs.

The library tests import ``marsis_sim`` from ``src/`` (no compiled module there), so they
hold the reference; these load the installed extension explicitly. Marked integration,
as the tests of the installed workspace are: ``make mutate`` copies src/ and tests/ only,
and runs the others."""
import sys

import numpy as np
import pytest

from marsis_sim.analysis.audit import doublet
from marsis_sim.physics.frames import axis_angle
from marsis_sim.physics.plant_model import PlantModel
from marsis_sim.simulate import simulate

from conftest import CONFIG, ROOT, plant_params

sys.path.insert(0, str(ROOT / "tests" / "helpers"))
from inprocess import adcs_controller  # noqa: E402

pytestmark = pytest.mark.integration


@pytest.fixture
def compiled(installed_kernel):
    if installed_kernel is None:
        pytest.skip("no ros_ws/install in this tree: nothing compiled to compare")
    return installed_kernel


def pair(monkeypatch, **overrides):
    """(compiled, reference) plants of the same parameters."""
    p = plant_params(**overrides)
    c = PlantModel(p)
    monkeypatch.setenv("MARSIS_KERNEL", "python")
    r = PlantModel(p)
    monkeypatch.delenv("MARSIS_KERNEL")
    assert (c.integrator, r.integrator) == ("etdrk4-c", "etdrk4-python")
    return c, r


def tumble(*models):
    """A large-angle tumble with spinning wheels and vibrating booms, the same in each."""
    sc = models[0].sc
    eta = np.zeros(sc.n)
    for b in sc.vehicle.blocks:
        eta[b.index.start:b.index.start + 4] = [0.3, -0.2, 0.05, 0.02]
    x = sc.initial_state(axis_angle([1, 2, 3], 0.4), [0.02, -0.03, 0.04], [30.0, -12.0, 45.0], eta)
    for m in models:
        m.x = x.copy()


def run_both(c, r, n, dt=0.1):
    worst = 0.0
    for k in range(n):
        u = np.array([0.05 * np.sin(k / 50), -0.03, 0.02 * np.cos(k / 30)])
        d = None if k % 3 else [2e-3, -1e-3, 5e-4]          # held external torque, now and then
        c.step(dt, u, None, d)
        r.step(dt, u, None, d)
        scale = np.maximum(np.abs(r.x), 1.0)
        worst = max(worst, float(np.max(np.abs(c.x - r.x) / scale)))
    return worst


@pytest.mark.parametrize("substeps", [1, 4])
def test_compiled_step_equals_the_reference_in_a_tumble(compiled, monkeypatch, substeps):
    """1000 steps of 0.1 s: a tumbling vehicle with spinning wheels, vibrating booms, motor
    torques, a held disturbance and the gravity gradient near periapsis (measured: 2e-14)."""
    c, r = pair(monkeypatch, plant={"substeps": substeps})
    tumble(c, r)
    assert run_both(c, r, 1000) < 1e-11
    assert np.abs(c.x[4:7]).max() > 1e-2                     # it is still tumbling


@pytest.mark.parametrize("orbit", [
    {"apoapsis_altitude_m": 3.0e7, "t_periapsis_s": 4000.0},    # e > 0.8: the apoapsis starter
    {"t_periapsis_s": -2.0e4},                                  # far from periapsis, M < 0 and > 0
])
def test_compiled_kepler_and_gravity_gradient_match_on_other_orbits(compiled, monkeypatch, orbit):
    c, r = pair(monkeypatch, orbit=orbit)
    if "apoapsis_altitude_m" in orbit:
        assert r.orbit.e > 0.8
    tumble(c, r)
    assert run_both(c, r, 300, dt=1.0) < 1e-11


def test_compiled_step_without_gravity_gradient_conserves_momentum_and_energy(compiled, monkeypatch):
    """The conservation test of the reference, held by the compiled step: no damping, control
    or external torque, 50 s at 0.01 s (the issue asks for 1e-10 and 1e-8; as the reference's
    test, at 0.02 s the light mass-budget bus tumbles fast enough for the step's error to reach
    1.3e-10)."""
    c, _ = pair(monkeypatch, plant={"gravity_gradient": False}, vehicle={"damping_ratio": 0.0})
    assert c.sc.zeta == 0.0
    tumble(c)
    sc, x0 = c.sc, c.x.copy()
    H0, E0 = sc.angular_momentum_mci(x0), sc.energy(x0)
    for _ in range(5000):
        c.step(0.01, np.zeros(3))
    assert np.linalg.norm(sc.angular_momentum_mci(c.x) - H0) / np.linalg.norm(H0) < 1e-10
    assert abs(sc.energy(c.x) - E0) / E0 < 1e-8
    assert np.linalg.norm(c.x[4:7] - x0[4:7]) > 1e-3


def test_paper_closed_loop_run_is_the_same_with_either_step(compiled, monkeypatch):
    c, r = pair(monkeypatch)
    ctrl = adcs_controller(CONFIG, 0.1)
    tc = simulate(c, 0.1, 1000, ctrl, doublet())
    tr = simulate(r, 0.1, 1000, adcs_controller(CONFIG, 0.1), doublet())
    assert np.abs(tr.euler_rad[:, 1]).max() > 1e-3            # the doublet moved the bus
    np.testing.assert_allclose(tc.euler_rad, tr.euler_rad, rtol=0, atol=1e-12)
    np.testing.assert_allclose(tc.wheel_speed_rad_s, tr.wheel_speed_rad_s, rtol=0, atol=1e-9)
    np.testing.assert_allclose(tc.tip_deflection_body_m, tr.tip_deflection_body_m, rtol=0, atol=1e-12)


def test_the_reference_is_kept_where_the_compiled_step_cannot_follow(compiled, monkeypatch):
    assert PlantModel(plant_params()).integrator == "etdrk4-c"
    solar = {"solar_pressure": {"enabled": True}}
    assert PlantModel(plant_params(plant=solar)).integrator == "etdrk4-python"
    assert PlantModel(plant_params(plant={"model": "rigid"})).integrator == "rk4"
    monkeypatch.setenv("MARSIS_KERNEL", "python")
    assert PlantModel(plant_params()).integrator == "etdrk4-python"


def test_compiled_step_refuses_arrays_of_the_wrong_size_or_type(compiled, monkeypatch):
    c, _ = pair(monkeypatch)
    c.prepare(0.1)
    c.step(0.1, np.zeros(3))
    s = c._compiled[0.1]
    x, u, tau = c.x, np.zeros(3), np.zeros(3)
    good = (s.S, s.EPT, s.RQ, s.RE2Q, s.A, x, u, np.empty_like(x), 0.0, 0.1, s.orb, tau)
    compiled.step(*good)
    for i, bad in ((5, x[:-1]), (6, np.zeros(2)), (6, np.zeros(3, np.float32)), (7, np.empty(3)),
                   (10, s.orb[:-1]), (11, np.zeros(4)), (1, s.EPT[:-1])):
        args = list(good)
        args[i] = bad
        with pytest.raises(ValueError, match="_etdrk4.step"):
            compiled.step(*args)
    ro = np.empty_like(x)
    ro.flags.writeable = False
    with pytest.raises((ValueError, BufferError, TypeError)):
        compiled.step(*good[:7], ro, *good[8:])


def test_compiled_euler_angles_equal_the_math_module_bit_for_bit(compiled):
    """The compiled Euler angles (used for a batch and for a run's samples) are the scalar
    path's (math.asin, math.atan2), element by element, also at the +/-90 deg pitch clip."""
    from marsis_sim.physics import batch
    rng = np.random.default_rng(7)
    q = rng.normal(size=(5000, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    q[:3] = [[0.5, 0.5, 0.5, 0.5], [np.sqrt(0.5), 0, 0, np.sqrt(0.5)], [0, 0, 0, 1.0]]   # clip, 90 deg, identity
    compiled = batch.euler_zxy(q)
    one_by_one = np.concatenate([batch.euler_zxy(q[i:i + 1]) for i in range(q.shape[0])])
    np.testing.assert_array_equal(compiled, one_by_one)
    assert np.isclose(compiled[1, 0], np.pi / 2)
