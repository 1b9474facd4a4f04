"""Rigid bus with wheels: conservation laws, an analytic solution, an independent integrator."""
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from marsis_sim.physics.frames import axis_angle, dcm
from marsis_sim.physics.spacecraft import RigidSpacecraft, SpacecraftParams

from conftest import plant_params


def spacecraft(**wheel_overrides):
    p = plant_params()
    p["wheels"].update(wheel_overrides)
    return RigidSpacecraft(SpacecraftParams.from_dict(p))


def free(t, x):
    return np.zeros(3)


def propagate(sc, x, dt, n, u=None):
    u = np.zeros(sc.n_wheels) if u is None else u
    for k in range(n):
        x = sc.rk4_step(x, k * dt, dt, u, free)
    return x


def test_torque_free_tumbling_conserves_momentum_and_energy():
    sc = spacecraft()
    x0 = sc.initial_state(axis_angle([1, 2, 3], 0.4), [0.05, -0.08, 0.11], [30.0, -12.0, 45.0])
    H0, T0 = sc.angular_momentum_mci(x0), sc.kinetic_energy(x0)
    x = propagate(sc, x0, 0.01, 10000)                      # 100 s
    drift = np.linalg.norm(sc.angular_momentum_mci(x) - H0) / np.linalg.norm(H0)
    assert drift < 1e-10
    assert abs(sc.kinetic_energy(x) - T0) / T0 < 1e-10
    assert np.linalg.norm(x[4:7] - x0[4:7]) > 1e-3          # it really tumbled


def test_internal_wheel_torque_exchanges_but_conserves_momentum():
    sc = spacecraft()
    x0 = sc.initial_state([0, 0, 0, 1.0], [0.01, 0.02, -0.01])
    H0 = sc.angular_momentum_mci(x0)
    x = propagate(sc, x0, 0.01, 10000, u=np.array([0.1, -0.2, 0.3]))
    assert np.linalg.norm(sc.angular_momentum_mci(x) - H0) / np.linalg.norm(H0) < 1e-10
    # the wheels absorbed u * t of absolute momentum each
    np.testing.assert_allclose(x[7:] - x0[7:], [10.0, -20.0, 30.0], rtol=1e-12)


def test_axisymmetric_precession_matches_closed_form():
    # J1 = J3 (roll, pitch), wheels locked at zero relative speed: Euler's axisymmetric solution
    sc = spacecraft(spin_inertia_kgm2=1e-6)
    J = sc.J_eff
    w0 = np.array([0.02, 0.1, 0.0])       # spin about the symmetry axis Y plus transverse rate
    x0 = sc.initial_state([0, 0, 0, 1.0], w0)
    x0[7:] = 0.0                          # wheels with zero absolute momentum (negligible inertia)
    t_end = 50.0
    x = propagate(sc, x0, 0.005, int(t_end / 0.005))
    lam = (J[1, 1] - J[0, 0]) / J[0, 0] * w0[1]
    wx = w0[0] * np.cos(lam * t_end)
    wz = -w0[0] * np.sin(lam * t_end)
    np.testing.assert_allclose(x[4:7], [wx, w0[1], wz], atol=1e-9)


def test_rk4_agrees_with_independent_dop853():
    sc = spacecraft()
    x0 = sc.initial_state(axis_angle([0.3, -1, 0.2], 1.0), [0.03, -0.02, 0.05], [10, 20, -30])
    u = np.array([0.05, 0.0, -0.02])
    x = propagate(sc, x0, 0.01, 2000, u=u)
    ref = solve_ivp(lambda t, y: sc.derivatives(y, u, np.zeros(3)), (0, 20.0), x0,
                    method="DOP853", rtol=1e-12, atol=1e-14).y[:, -1]
    ref[0:4] /= np.linalg.norm(ref[0:4])
    np.testing.assert_allclose(x, ref, atol=1e-9)
    np.testing.assert_allclose(dcm(x[0:4]), dcm(ref[0:4]), atol=1e-10)


def test_plant_wheel_limits():
    sc = spacecraft()
    x = sc.initial_state([0, 0, 0, 1.0], [0, 0, 0], [0.0, 49.975, -50.0])   # 9.995, -10 N m s
    rep = sc.apply_wheel_limits(x, np.array([2.0, 0.9, -0.1]), 0.01)
    assert rep.applied_nm[0] == pytest.approx(1.0) and rep.torque_saturated[0]
    assert rep.applied_nm[1] == pytest.approx((10.0 - 9.995) / 0.01) and rep.momentum_saturated[1]
    assert rep.applied_nm[2] == 0.0 and rep.momentum_saturated[2]


def test_kinetic_energy_of_spinning_wheels_on_a_bus_at_rest():
    """Bus at rest, wheels spinning: the energy is the wheels' 1/2 Js Omega^2 alone."""
    sc = spacecraft()
    Om = np.array([10.0, -20.0, 30.0])
    x = sc.initial_state([0, 0, 0, 1.0], [0, 0, 0], Om)
    assert sc.kinetic_energy(x) == pytest.approx(0.5 * sc.params.wheels.spin_inertia_kgm2 * Om @ Om, rel=1e-14)


def test_a_wheel_resting_at_its_momentum_limit_is_reported_saturated():
    """A wheel at its momentum limit (10 N m s) with no torque asked of it cannot absorb any
    more momentum in that direction: the limits report it saturated (the ADCS status and the
    SIL's saturation verdicts read the flag), though nothing was clipped; one at half the limit
    is not."""
    sc = spacecraft()
    x = sc.initial_state([0, 0, 0, 1.0], [0, 0, 0], [50.0, 25.0, -50.0])     # 10, 5, -10 N m s
    rep = sc.apply_wheel_limits(x, np.zeros(3), 0.1)
    np.testing.assert_array_equal(rep.applied_nm, 0.0)
    assert rep.momentum_saturated.tolist() == [True, False, True]
    assert rep.torque_saturated.tolist() == [False, False, False]


def test_a_flat_plate_inertia_is_physical_within_round_off_and_not_beyond():
    """The triangle inequality ``Jz <= Jx + Jy`` holds with equality for a flat plate; an
    inertia read from a file may exceed it by round-off (1e-10 relative here: accepted), not
    by 1e-6 (a body no mass distribution can have: rejected)."""
    from marsis_sim.params import ParameterError
    from marsis_sim.physics.spacecraft import require_inertia
    for excess, ok in ((1e-10, True), (1e-6, False)):
        J = np.diag([400.0, 600.0, 1000.0 * (1 + excess)]).ravel().tolist()
        if ok:
            require_inertia({"spacecraft": {"inertia_kgm2": J}}, "spacecraft.inertia_kgm2")
        else:
            with pytest.raises(ParameterError, match="triangle inequality"):
                require_inertia({"spacecraft": {"inertia_kgm2": J}}, "spacecraft.inertia_kgm2")


def test_rk4_step_is_the_classical_tableau_and_normalises_only_the_quaternion():
    """One step written out from the derivatives (Kutta's 1/6, 1/3, 1/3, 1/6 weights) for a
    fast tumble (1 rad/s, 0.1 s: the RK4 quaternion leaves the unit sphere by 1.1e-9, so a
    normalisation that reached the rates would show): rates and wheel momenta exactly as the
    tableau gives them, the quaternion that result normalised."""
    sc = spacecraft()
    x = sc.initial_state(axis_angle([1, -2, 0.5], 0.7), [1.0, -0.6, 0.8], [20.0, -30.0, 10.0])
    u = np.array([0.05, -0.02, 0.03])

    def tau(t, xs):
        return np.array([1e-3 * t, -2e-3, 0.5e-3]) * xs[3]

    dt = 0.1
    f = sc.derivatives
    k1 = f(x, u, tau(0.0, x))
    k2 = f(x + 0.5 * dt * k1, u, tau(0.05, x + 0.5 * dt * k1))
    k3 = f(x + 0.5 * dt * k2, u, tau(0.05, x + 0.5 * dt * k2))
    k4 = f(x + dt * k3, u, tau(0.1, x + dt * k3))
    want = x + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
    assert abs(np.linalg.norm(want[0:4]) - 1.0) > 1e-10          # the normalisation matters here
    got = sc.rk4_step(x, 0.0, dt, u, tau)
    np.testing.assert_allclose(got[4:], want[4:], rtol=1e-15, atol=0)
    np.testing.assert_allclose(got[0:4], want[0:4] / np.linalg.norm(want[0:4]), rtol=0, atol=1e-15)
