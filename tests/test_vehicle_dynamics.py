"""The flexible vehicle's nonlinear dynamics: conservation, an independent integrator,
the linear model against the nonlinear plant, and the closed loop against python-control."""
import sys

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from marsis_sim.analysis.audit import doublet, linear_closed_loop_run
from marsis_sim.physics.vehicle.model import load_vehicle
from marsis_sim.analysis.metrics import fit_damped_sine
from marsis_sim.physics.frames import axis_angle, qconj, qmul
from marsis_sim.physics.plant_model import PlantModel
from marsis_sim.simulate import simulate
from marsis_sim.physics.vehicle.dynamics import FlexibleSpacecraft
from marsis_sim.physics.vehicle.modes import vehicle_modes
from marsis_sim.physics.vehicle.statespace import state_space

from conftest import CONFIG, ROOT, plant_params, vehicle

sys.path.insert(0, str(ROOT / "tests" / "helpers"))
from inprocess import adcs_controller  # noqa: E402

ZERO3 = np.zeros(3)


def free(t, q):
    return ZERO3


def vibrating(sc):
    eta = np.zeros(sc.n)
    for b in sc.vehicle.blocks:
        eta[b.index.start:b.index.start + 4] = [0.3, -0.2, 0.05, 0.02]
    return sc.initial_state(axis_angle([1, 2, 3], 0.4), [0.02, -0.03, 0.04], [30.0, -12.0, 45.0], eta)


def test_tumbling_vehicle_with_vibrating_booms_conserves_momentum_and_energy():
    """No damping, control or external torque; 50 s at 0.01 s steps (measured: momentum
    2.1e-12, energy 3.9e-14; the issue asks for 1e-10 and 1e-8. At 0.02 s steps the light
    mass-budget bus tumbles fast enough for the fourth-order error to reach 1.3e-10)."""
    sc = FlexibleSpacecraft(vehicle(damping_ratio=0.0))
    x0 = vibrating(sc)
    H0, E0 = sc.angular_momentum_mci(x0), sc.energy(x0)
    x = x0
    for k in range(5000):
        x = sc.step(x, 0.01 * k, 0.01, ZERO3, free)
    assert np.linalg.norm(sc.angular_momentum_mci(x) - H0) / np.linalg.norm(H0) < 1e-10
    assert abs(sc.energy(x) - E0) / E0 < 1e-8
    assert np.linalg.norm(x[4:7] - x0[4:7]) > 1e-3                        # it tumbled
    tips = sc.vehicle.tip_deflection_body_m(sc.split(x)[3])
    assert 0.05 < np.abs(tips).max() < 2.0                                  # and vibrated


def test_damping_dissipates_energy():
    sc = FlexibleSpacecraft(vehicle(damping_ratio=0.02))
    x = x0 = vibrating(sc)
    for k in range(1000):
        x = sc.step(x, 0.1 * k, 0.1, ZERO3, free)
    H0 = sc.angular_momentum_mci(x0)
    assert np.linalg.norm(sc.angular_momentum_mci(x) - H0) / np.linalg.norm(H0) < 1e-8
    assert sc.energy(x) < 0.999 * sc.energy(x0)


def test_etdrk4_against_dop853_and_its_order():
    """The same equations integrated by scipy's DOP853 at 1e-12: the exponential integrator
    agrees to 1e-8 at 0.05 s steps and its error falls 16 times per halving (4th order)."""
    sc = FlexibleSpacecraft(vehicle(modes_per_boom=4))
    x0 = vibrating(sc)
    u = np.array([0.1, -0.2, 0.05])
    ref = solve_ivp(lambda t, x: sc.derivatives(x, u, ZERO3), (0, 20), x0, method="DOP853",
                    rtol=1e-12, atol=1e-12).y[:, -1]
    err = {}
    for h in (0.1, 0.05):
        x = x0
        for k in range(int(round(20 / h))):
            x = sc.step(x, k * h, h, u, free)
        err[h] = np.abs(x - ref).max() / np.abs(ref).max()
    assert err[0.05] < 1e-8
    assert 10 < err[0.1] / err[0.05] < 25


def test_etdrk4_with_a_time_and_attitude_dependent_torque():
    """An external torque that varies in time (0.3 Hz) and with the attitude (the inertial x
    axis seen in body, times 5 N m): every stage must evaluate it at its own time and its own
    quaternion. Against DOP853 at 1e-12 over 20 s at 0.05 s steps, measured 3.5e-10 relative;
    tolerance 2e-9 (six times). A stage evaluated at the wrong time or attitude errs far more."""
    from marsis_sim.physics.frames import dcm
    sc = FlexibleSpacecraft(vehicle(modes_per_boom=4))
    x0 = vibrating(sc)
    u = np.array([0.1, -0.2, 0.05])

    def tau(t, q):
        return 5.0 * dcm(np.asarray(q)).T[:, 0] * np.cos(2 * np.pi * 0.3 * t) + [0.0, 0.2 * t, 0.0]

    ref = solve_ivp(lambda t, x: sc.derivatives(x, u, tau(t, x[0:4] / np.linalg.norm(x[0:4]))),
                    (0, 20), x0, method="DOP853", rtol=1e-12, atol=1e-12).y[:, -1]
    x = x0
    for k in range(400):
        x = sc.step(x, k * 0.05, 0.05, u, tau)
    assert np.abs(x - ref).max() / np.abs(ref).max() < 2e-9


def test_derivatives_are_the_lagrange_equations():
    """Energy rate of the right-hand side equals the power of the motor torques on the
    wheels' relative motion (none from the internal gyroscopic terms)."""
    sc = FlexibleSpacecraft(vehicle(damping_ratio=0.0, modes_per_boom=4))
    x = vibrating(sc)
    u = np.array([0.3, -0.1, 0.2])
    dx = sc.derivatives(x, u, ZERO3)
    eps = 1e-6
    dE = (sc.energy(x + eps * dx) - sc.energy(x - eps * dx)) / (2 * eps)
    assert dE == pytest.approx(u @ sc.wheel_speed_rad_s(x), rel=1e-6)


def test_nonlinear_open_loop_frequency_is_the_linear_eigenvalue():
    """A small doublet: the bus oscillation seen in the nonlinear plant (damped-sine fit)
    equals the pitch-coupled linear eigenfrequency (natural frequencies both) within 0.02 %
    (measured 0.004 %), and it decays at that pole's damping ratio (0.032, the booms' 2 %
    raised by the coupling with the light mass-budget bus) within 1 % (measured 0.09 %)."""
    from marsis_sim.physics.vehicle.statespace import poles
    p = plant_params(plant={"gravity_gradient": False})
    tr = simulate(PlantModel(p), 0.1, 1000, None, doublet())
    after = tr.t_s > 25
    fit = fit_damped_sine(tr.t_s[after], tr.euler_rad[after, 1])
    f_lin = next(m.frequency_hz for m in vehicle_modes(vehicle(), 12) if m.bus_axis == "pitch")
    assert fit.natural_frequency_hz == pytest.approx(f_lin, rel=2e-4)
    pole = min(poles(state_space(vehicle()).sys), key=lambda q: abs(q.frequency_hz - f_lin))
    assert pole.frequency_hz == pytest.approx(f_lin, rel=1e-4)           # (damping moves it a little)
    assert 0.025 < pole.damping < 0.04                                   # 2 % raised by the coupling
    assert fit.damping == pytest.approx(pole.damping, rel=0.01)
    assert abs(np.degrees(tr.euler_rad[:, [0, 2]])).max() < 1e-9           # roll and yaw still


def test_state_space_doublet_response_equals_the_nonlinear_plant():
    """Open loop, no gravity gradient: python-control's sampled response of the state-space
    model and the nonlinear plant agree in pitch and tip deflection (the issue asks 1 %;
    measured 2.6e-9 and 2e-15 of the peaks: the plant's exponential integrator is exact for
    the linear part, and the gyroscopic terms of a 0.4 deg motion are that small)."""
    import control
    v = vehicle()
    lin = state_space(v)
    sysd = control.c2d(lin.sys, 0.1, method="zoh")
    prof = doublet()
    n = 1000
    U = np.zeros((sysd.ninputs, n + 1))
    for k in range(n):
        U[2, k] = -prof.torque_body_nm(0.1 * k + 0.05)[2]       # via the pitch wheel
    y = control.forced_response(sysd, np.arange(n + 1) * 0.1, U).outputs
    p = plant_params(plant={"gravity_gradient": False})
    m = PlantModel(p)
    w0 = m.outputs().omega_body_mci_rad_s[2]
    q0 = m.x[0:4].copy()
    outs = [m.outputs()]
    for k in range(n):
        m.step(0.1, np.zeros(3), prof.torque_body_nm(0.1 * k + 0.05))
        outs.append(m.outputs())
    # plant rotation relative to its initial attitude, less the initial (orbit) rate
    rel = np.array([qmul(qconj(q0), o.q_mci_to_body) for o in outs])
    rot = 2 * np.arctan2(rel[:, 2], rel[:, 3]) - w0 * np.arange(n + 1) * 0.1
    theta = y[2]
    assert np.abs(rot - theta).max() < 1e-6 * np.abs(theta).max()
    tip_lin = y[6 + 3 + 3 * 1 + 1]                   # dipole_plus_x, body y
    tip_nl = np.array([o.boom_tip_deflection_body_m[1, 1] for o in outs])
    assert np.abs(tip_nl - tip_lin).max() < 1e-6 * np.abs(tip_lin).max()
    assert np.abs(tip_lin).max() > 0.01                               # centimetres, not nothing


@pytest.mark.parametrize("zeta", [0.02, 0.05])
def test_closed_loop_nonlinear_plant_and_flight_software_match_the_linear_loop(zeta):
    """The plant with the shipped ADCS in process against the independent linear closed loop
    (state space + PD gains + sampling, by python-control): pitch within 0.2 % and the pitch
    wheel's momentum within 1 % of their peaks (measured 0.02 % and 0.29 %: the linear loop
    leaves out the orbit, whose rate the wheel carries in the nonlinear run)."""
    p = plant_params(vehicle={"damping_ratio": zeta})
    m = PlantModel(p)
    tr = simulate(m, 0.1, 1000, adcs_controller(CONFIG, 0.1), doublet())
    lin = linear_closed_loop_run(load_vehicle("predictive", zeta), 0.1, 100.0, doublet())
    pitch = tr.euler_rad[:, 1]
    assert np.abs(pitch - lin.euler_rad[:, 1]).max() < 0.002 * np.abs(lin.euler_rad[:, 1]).max()
    h = tr.wheel_momentum_nms[:, 2]
    assert np.abs(h - lin.pitch_wheel_nms).max() < 0.01 * np.abs(lin.pitch_wheel_nms).max()
    # and a broken loop does not pass: no controller at all
    tr0 = simulate(PlantModel(p), 0.1, 1000, None, doublet())
    assert np.abs(tr0.euler_rad[:, 1] - lin.euler_rad[:, 1]).max() > 0.5 * np.abs(lin.euler_rad[:, 1]).max()
