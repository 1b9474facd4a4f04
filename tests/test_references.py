"""Independent references for the physics that reaches the loop, written apart from the code
they check (Basilisk's habit: a second model of the same quantity).

* the rigid rotational equations written again with a direction-cosine matrix and relative
  wheel speeds as states, gravity gradient in vector form, integrated by scipy's DOP853;
* the pitch libration frequency of a rigid body in a circular orbit, in closed form;
* the sampled closed loop ``J s^2 + Kd s + Kp`` under the paper's doublet, built with
  python-control from the gains and the inertia alone;
* published attitude quantities against the frames library.
Tolerances are the measured errors times a stated margin (never the round-off floor).
"""
import control
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from marsis_sim.analysis.metrics import fit_damped_sine
from marsis_sim.physics.frames import axis_angle, dcm, euler_zxy, from_euler_zxy
from marsis_sim.physics.plant_model import PlantModel
from marsis_sim.simulate import simulate
from marsis_sim.physics.spacecraft import RigidSpacecraft, SpacecraftParams

from conftest import CONFIG, adcs_params, plant_params

MU = 4.282837e13


# ---- the rigid equations, written again ---------------------------------------------------
def reference_rhs(J, A, Js, u, torque):
    """State ``[R (9, body -> MCI, row-major), omega (3), Omega (N relative wheel speeds)]``.

    Angular momentum ``H = J omega + Js A Omega`` (``J`` with the wheels as locked masses);
    ``dH/dt|inertial = tau``: ``J omega' + Js A Omega' + omega x H = tau``; each wheel's axial
    equation ``Js (a_i . omega' + Omega_i') = u_i``; kinematics ``R' = R [omega x]``."""
    J = np.asarray(J, float)
    Jw = J - Js * A @ A.T

    def rhs(t, y):
        R = y[0:9].reshape(3, 3)
        w, Om = y[9:12], y[12:]
        H = J @ w + Js * A @ Om
        wdot = np.linalg.solve(Jw, torque(t, R) - A @ u - np.cross(w, H))
        Omdot = u / Js - A.T @ wdot
        W = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
        return np.concatenate([(R @ W).ravel(), wdot, Omdot])
    return rhs


def gravity_gradient_vector(J, r_mci, R):
    """``3 mu / |r|^5 r_b x (J r_b)`` with ``r_b = R^T r`` (vector form)."""
    rb = R.T @ r_mci
    return 3 * MU / np.linalg.norm(rb) ** 5 * np.cross(rb, J @ rb)


def test_rigid_plant_equals_the_independent_equations_with_time_and_attitude_dependent_torque():
    """A tumbling bus (0.05 rad/s), spinning wheels and motor torques, under gravity gradient at
    a fixed point 4000 km out plus a 0.5 Hz sinusoidal torque: the plant's RK4 (0.01 s) against
    the independent model (DOP853, 1e-12) over 20 s. Measured: attitude 2e-12, body rate
    4e-14 rad/s, wheel speed 3e-11 rad/s; tolerances 100 times that. Catches wrong signs of
    the wheel reaction, the gyroscopic term and the relative wheel speed, the quaternion
    product order, and a torque evaluated at the wrong stage time."""
    p = plant_params()
    sc = RigidSpacecraft(SpacecraftParams.from_dict(p))
    J = sc.params.inertia_kgm2 + np.array([[0, 30, -20], [30, 0, 10], [-20, 10, 0]])  # products too
    sc = RigidSpacecraft(SpacecraftParams.from_dict({**p, "spacecraft": {**p["spacecraft"],
                                                                          "inertia_kgm2": J.ravel().tolist()}}))
    A, Js = sc.params.wheels.axes_body, sc.params.wheels.spin_inertia_kgm2
    r = np.array([2.5e6, -3.0e6, 0.8e6])
    amp = np.array([0.02, -0.03, 0.01])

    def torque_R(t, R):
        return gravity_gradient_vector(J, r, R) * 1e3 + amp * np.sin(2 * np.pi * 0.5 * t)

    def torque_q(t, q):
        return torque_R(t, dcm(q))

    q0 = axis_angle([0.3, -1.0, 0.2], 1.0)
    w0 = np.array([0.03, -0.02, 0.05])
    Om0 = np.array([10.0, 20.0, -30.0])
    u = np.array([0.05, 0.0, -0.02])
    x = sc.initial_state(q0, w0, Om0)
    for k in range(2000):
        x = sc.step(x, 0.01 * k, 0.01, u, torque_q)
    y0 = np.concatenate([dcm(q0).ravel(), w0, Om0])
    ref = solve_ivp(reference_rhs(J, A, Js, u, torque_R), (0, 20.0), y0, method="DOP853",
                    rtol=1e-12, atol=1e-13).y[:, -1]
    np.testing.assert_allclose(dcm(x[0:4]), ref[0:9].reshape(3, 3), atol=2e-10)
    np.testing.assert_allclose(x[4:7], ref[9:12], atol=4e-12)
    np.testing.assert_allclose(sc.wheel_speed_rad_s(x), ref[12:], atol=3e-9)


# ---- gravity gradient: the pitch libration -------------------------------------------------
def test_pitch_libration_in_a_circular_orbit_has_its_closed_form_frequency():
    """A rigid body in a circular orbit, pitched 1 deg from LVLH, no control, free wheels:
    ``theta'' = -3 n^2 (Jx - Jy) / (Jz - Js) theta`` (free wheels keep their absolute spin, so
    the pitch wheel's spin inertia does not turn with the bus). The plant's pitch oscillates at
    that frequency (measured 1e-5 apart, amplitude effect ~theta^2 / 4 = 8e-5; tolerance 5e-4)
    about LVLH, so the orbit, the LVLH frame and the gravity-gradient torque (its factor 3,
    its sign and its being on) are all held by one number."""
    J = [1200.0, 0, 0, 0, 300.0, 0, 0, 0, 1400.0]
    alt = 400e3
    p = plant_params(plant={"model": "rigid", "initial": {"euler_lvlh_to_body_deg": [0.0, 1.0, 0.0]}},
                     spacecraft={"inertia_kgm2": J},
                     orbit={"periapsis_altitude_m": alt, "apoapsis_altitude_m": alt})
    m = PlantModel(p)
    n = np.sqrt(MU / (m.orbit.p.mars_radius_m + alt) ** 3)
    Js = m.wheels.spin_inertia_kgm2
    f_ref = n * np.sqrt(3 * (1200.0 - 300.0) / (1400.0 - Js)) / (2 * np.pi)
    dt = 10.0
    tr = simulate(m, dt, int(2.5 / f_ref / dt))
    pitch = tr.euler_rad[:, 1]
    assert np.max(np.abs(pitch)) == pytest.approx(np.deg2rad(1.0), rel=1e-3)   # about LVLH, no drift
    fit = fit_damped_sine(tr.t_s, pitch, f_ref)
    assert fit.frequency_hz == pytest.approx(f_ref, rel=5e-4)
    assert abs(fit.damping) < 1e-4
    # roll and yaw stay still: the pure pitch libration is decoupled
    assert np.max(np.abs(tr.euler_rad[:, [0, 2]])) < 1e-9


# ---- the closed loop against an independent linear loop ----------------------------------
def sampled_pitch_loop(J_eff, kp, kd, dt, disturbance_nm):
    """Pitch ``J_eff theta'' = tau_c + tau_d`` with ``tau_c = -kp theta_k - kd theta'_k`` held
    over each step and the disturbance held at its mid-step value; exact ZOH discretisation
    by python-control. Returns theta_k and the wheel's relative momentum change (the wheel
    absorbs ``-tau_c``: ``h_k = -sum tau_c dt`` plus the disturbance it produced)."""
    plant = control.ss([[0, 1], [0, 0]], [[0], [1 / J_eff]], np.eye(2), 0)
    d = control.c2d(plant, dt, "zoh")
    Ad, Bd = np.asarray(d.A), np.asarray(d.B).ravel()
    x = np.zeros(2)
    theta, h = [0.0], [0.0]
    for tau_d in disturbance_nm:
        tau_c = -kp * x[0] - kd * x[1]
        x = Ad @ x + Bd * (tau_c + tau_d)
        theta.append(x[0])
        h.append(h[-1] - (tau_c + tau_d) * dt)        # what the bus gets, the wheel loses
    return np.array(theta), np.array(h)


def test_rigid_closed_loop_equals_the_independent_sampled_linear_loop():
    """The paper's doublet on the pitch wheel, the flight software (PD + feedforward, Table 3)
    closing the loop at 10 Hz on the rigid plant near periapsis, against the sampled linear
    loop built from the gains and the pitch inertia alone. The wheel also carries the momentum
    that turns the bus with LVLH, whose rate changes near periapsis (``J_z dn``, 2e-3 N m s
    over the run): added to the reference. Measured: pitch within 1.6e-5 of the 0.127 deg
    peak, wheel momentum within 1.4e-4 of its 1.07 N m s peak (the rest: gravity gradient and
    the rate terms of the relative momentum); tolerances ten times that. A flipped derivative
    sign, allocation sign or wheel reaction sign moves the peak by far more, or diverges."""
    import sys
    from pathlib import Path
    sys.path.insert(0, str(Path(__file__).parent / "helpers"))
    from inprocess import adcs_controller
    from marsis_sim.analysis.audit import doublet
    dt = 0.1
    m = PlantModel(plant_params(plant={"model": "rigid"}))
    tr = simulate(m, dt, 1000, adcs_controller(CONFIG, dt, None), doublet())      # (the rigid bus's model)
    a = adcs_params()
    kp, kd = a["gains"]["pitch"]["kp_nm_per_rad"], a["gains"]["pitch"]["kd_nms_per_rad"]
    Jz = m.inertia_kgm2[2, 2]
    theta, h = sampled_pitch_loop(Jz - m.wheels.spin_inertia_kgm2, kp, kd, dt, tr.disturbance_nm[:, 2])
    n = np.array([m.orbit.sample(t).lvlh_rate_rad_s for t in tr.t_s])
    h = h - Jz * (n - n[0])
    pitch = tr.euler_rad[:, 1]
    peak = np.max(np.abs(theta))
    assert np.rad2deg(peak) == pytest.approx(0.1265, abs=0.0005)
    assert np.max(np.abs(pitch - theta)) < 1.6e-4 * peak
    h_pitch = tr.wheel_momentum_nms[:, 2] - tr.wheel_momentum_nms[0, 2]
    assert np.max(np.abs(h_pitch - h)) < 1.4e-3 * np.max(np.abs(h))
    assert np.max(np.abs(h)) == pytest.approx(1.072, abs=0.002)


# ---- published attitude quantities ---------------------------------------------------------
def test_initial_attitude_is_published_back_and_euler_angles_match_the_frames_library():
    """An initial Euler attitude relative to LVLH (roll 5, pitch -10, yaw 20 deg) comes back
    from the plant's outputs to 1e-12, its quaternion is the frames library's, and the body
    rate relative to LVLH is the initial offset rate alone."""
    rate = [1e-3, -2e-3, 5e-4]
    m = PlantModel(plant_params(plant={"initial": {"euler_lvlh_to_body_deg": [5.0, -10.0, 20.0],
                                                   "omega_body_lvlh_rad_s": rate}}))
    out = m.outputs()
    np.testing.assert_allclose(np.rad2deg(out.euler_rad), [5.0, -10.0, 20.0], atol=1e-10)
    q_ref = from_euler_zxy(*np.deg2rad([5.0, -10.0, 20.0]))
    assert abs(abs(np.dot(out.q_lvlh_to_body, q_ref)) - 1) < 1e-14
    np.testing.assert_allclose(out.omega_body_lvlh_rad_s, rate, atol=1e-15)
    # after some motion, the published angles are still the frames library's of the quaternion
    for _ in range(20):
        m.step(1.0, np.array([0.01, -0.02, 0.015]))
    out = m.outputs()
    np.testing.assert_allclose(out.euler_rad, euler_zxy(out.q_lvlh_to_body), atol=1e-14)
    n = out.orbit.lvlh_rate_rad_s
    lvlh_z_body = dcm(out.q_lvlh_to_body).T @ [0, 0, 1]
    np.testing.assert_allclose(out.omega_body_lvlh_rad_s, out.omega_body_mci_rad_s - n * lvlh_z_body,
                               atol=1e-16)


def test_boom_tips_lag_a_pitch_acceleration_in_body_axes():
    """A +1 N m pitch torque on the bus at rest for 1 s: each boom's tip lags the rotation,
    in the body plane normal to pitch. A point at +X moves toward +Y, so the +X dipole's tip
    is left behind toward -Y; the -X dipole's toward +Y; the monopole (+Y, nadir) toward +X.
    The deflections stay in the XY plane (out of plane: measured 3e-12 of in plane; < 1e-11)."""
    m = PlantModel(plant_params(plant={"gravity_gradient": False}))
    for _ in range(10):
        m.step(0.1, np.zeros(3), None, [0.0, 0.0, 1.0])
    out = m.outputs()
    tip = dict(zip(out.boom_names, out.boom_tip_deflection_body_m))
    assert tip["dipole_plus_x"][1] < -1e-3 and tip["dipole_minus_x"][1] > 1e-3
    assert tip["monopole"][0] > 1e-4
    for name, along in (("dipole_plus_x", 0), ("dipole_minus_x", 0), ("monopole", 1)):
        in_plane = np.abs(tip[name]).max()
        assert abs(tip[name][2]) < 1e-11 * in_plane and abs(tip[name][along]) < 1e-12 * in_plane, name


def test_disturbance_is_sampled_at_mid_step():
    """The disturbance acting over ``[t_k, t_k + dt)`` is the profile's value at
    ``t_k + dt / 2`` (the node and the in-process loop share the rule; the recorded run equals
    the in-process loop bit for bit, tests/test_loop_integration.py): a 3 Hz sine, written
    here from its definition, to 1e-12 N m."""
    from marsis_sim.physics.disturbance import TorqueProfile
    prof = {"kind": "sine", "route": "external", "axis_body": [0.6, 0.0, 0.8], "amplitude_nm": 0.2,
            "start_s": 0.25, "frequency_hz": 3.0, "cycles": 4.0}
    dt = 0.01
    tr = simulate(PlantModel(plant_params(plant={"model": "rigid"})), dt, 200, None,
                  TorqueProfile.from_dict({"profile": prof}))
    s = np.arange(200) * dt + dt / 2 - 0.25
    mag = np.where((s >= 0) & (s < 4 / 3.0), 0.2 * np.sin(2 * np.pi * 3.0 * s), 0.0)
    np.testing.assert_allclose(tr.disturbance_nm, np.outer(mag, [0.6, 0.0, 0.8]), rtol=0, atol=1e-12)
    # and it acts: on the bus directly (external route, the wheels untouched) as through the
    # wheels (the same bus torque; the wheels absorb it) the body moves alike about the torque's
    # axes (the spun-up wheels add a 1e-8 rad/s gyroscopic rate about y, far below 1e-3 of it)
    tr_w = simulate(PlantModel(plant_params(plant={"model": "rigid"})), dt, 200, None,
                    TorqueProfile.from_dict({"profile": {**prof, "route": "wheels"}}))
    dw = tr.omega_body_mci_rad_s - tr.omega_body_mci_rad_s[0]
    assert np.max(np.abs(dw[:, 0])) > 1e-5
    np.testing.assert_allclose(tr.omega_body_mci_rad_s[:, [0, 2]], tr_w.omega_body_mci_rad_s[:, [0, 2]],
                               rtol=0, atol=1e-3 * np.max(np.abs(dw)))
    spin = tr.wheel_speed_rad_s + tr.omega_body_mci_rad_s      # absolute spin (axes = body axes)
    np.testing.assert_allclose(spin, np.broadcast_to(spin[0], spin.shape), rtol=0, atol=1e-12)
    assert np.abs(tr_w.wheel_speed_rad_s - tr_w.wheel_speed_rad_s[0]).max() > 1e-3


# ---- the flexible closed loop by a second route ---------------------------------------------
def full_assembly_closed_loop(v, dt, n_steps, profile, n_modes=60):
    """The sampled PD loop on a modal model of the *full assembly* (every boom's direct FE
    model tied to the bus; no fixed-interface modes, no participation factors): its ``n_modes``
    lowest free-free modes (mass-normalised, scipy's shift-invert Lanczos), motor torques acting
    on the wheels' relative spin angles, the bus rotation and rate measured. Undamped.
    Returns pitch [rad] and the pitch wheel's relative speed [rad/s] at the steps."""
    from scipy.sparse.linalg import eigsh
    from marsis_sim.analysis.audit import gains
    from marsis_sim.physics.structure.boom import SHIFT
    from marsis_sim.physics.vehicle.assembly import full_assembly
    K, M = full_assembly(v.params)
    n, N = K.shape[0], v.params.wheels.count
    lam, Phi = eigsh(K, k=n_modes, M=M, sigma=-SHIFT, which="LM", v0=np.ones(n), tol=1e-14)
    lam = np.clip(lam, 0.0, None)
    Bq = np.zeros((n, N))
    Bq[6:6 + N] = np.eye(N)
    Z, I = np.zeros((n_modes, n_modes)), np.eye(n_modes)
    out = np.vstack([Phi[3:6], Phi[6 + 2:6 + 3]])            # bus rotation, pitch wheel angle
    C = np.block([[out[:3], np.zeros((3, n_modes))], [np.zeros((3, n_modes)), out[:3]],
                  [np.zeros((1, n_modes)), out[3:]]])
    plant = control.ss(np.block([[Z, I], [-np.diag(lam), Z]]),
                       np.vstack([np.zeros((n_modes, N)), Phi.T @ Bq]), C, 0)
    kp, kd = gains()
    P = np.linalg.pinv(v.wheel_axes)
    Kg = np.hstack([P @ np.diag(kp), P @ np.diag(kd), np.zeros((N, 1))])
    loop = control.feedback(control.c2d(plant, dt, "zoh"), Kg, sign=+1)
    U = np.zeros((N, n_steps + 1))
    for k in range(n_steps):
        U[:, k] = -P @ profile.torque_body_nm(k * dt + 0.5 * dt)
    y = control.forced_response(loop, np.arange(n_steps + 1) * dt, U).outputs
    return y[2], y[6]


def test_flexible_closed_loop_equals_a_second_route_through_the_full_assembly():
    """The paper's doublet, undamped booms, Table 3 gains at 10 Hz. The hybrid state-space model
    of the flight-software loop (``statespace``) against the same loop on the full assembly's
    own modes: pitch to 1e-7 of its peak and the pitch wheel's speed alike (tolerance 1e-6). The nonlinear plant with the flight software against it: pitch to
    2.0e-4 of the peak (the orbit: gravity gradient and the LVLH rate's variation; tolerance
    1e-3)."""
    import sys
    from pathlib import Path
    sys.path.insert(0, str(Path(__file__).parent / "helpers"))
    from inprocess import adcs_controller
    from marsis_sim.analysis.audit import doublet, linear_closed_loop_run
    from marsis_sim.physics.vehicle.model import load_vehicle
    dt, prof = 0.1, doublet()
    v = load_vehicle("predictive", damping_ratio=0.0)
    pitch_full, wheel_full = full_assembly_closed_loop(v, dt, 1000, prof)
    peak = np.max(np.abs(pitch_full))
    assert 0.05 < np.rad2deg(peak) < 0.2                       # the loop answered the doublet
    hyb = linear_closed_loop_run(v, dt, 100.0, prof)
    assert np.max(np.abs(hyb.euler_rad[:, 1] - pitch_full)) < 1e-6 * peak
    assert np.max(np.abs(hyb.pitch_wheel_rad_s - wheel_full)) < 1e-6 * np.max(np.abs(wheel_full))
    m = PlantModel(plant_params(vehicle={"damping_ratio": 0.0}))
    tr = simulate(m, dt, 1000, adcs_controller(CONFIG, dt), prof)
    assert np.max(np.abs(tr.euler_rad[:, 1] - pitch_full)) < 1e-3 * peak


def test_the_linear_model_driven_by_an_external_torque_equals_the_nonlinear_plant():
    """The state-space model's external-torque inputs (``tau_ext_x/y/z``), not only its wheel
    inputs: a doublet about a skewed body axis (all three axes at once) acting on the bus
    directly, the flight software's loop closed, undamped booms. The sampled linear loop
    against the nonlinear plant with the flight software in process, in the linear model's
    domain: near apoapsis, where the LVLH rate (which couples roll and yaw in the rotating frame,
    6e-3 of the response at periapsis) is 25 times smaller, 0.033 N m (at 0.33 N m the wheels'
    momentum couples the axes gyroscopically by 3e-3), and the plant's response to the torque
    taken as the difference from the same run without it. Measured: roll 2.3e-4, yaw 6.7e-5,
    pitch 2.6e-4 of each axis's peak, the boom tips 7.5e-5 of theirs; tolerance 1e-3. A sign
    or a column of the external input wrong, or the torque sent through the wheels, is off by
    the whole response."""
    import sys
    from pathlib import Path
    sys.path.insert(0, str(Path(__file__).parent / "helpers"))
    from inprocess import adcs_controller
    from marsis_sim.analysis.audit import gains
    from marsis_sim.physics.disturbance import TorqueProfile
    from marsis_sim.physics.vehicle.model import load_vehicle
    from marsis_sim.physics.vehicle.statespace import closed_loop, pd_gain, state_space
    dt, n, t0 = 0.1, 600, 17570.0                  # t0: apoapsis of the 250 x 15000 km orbit
    prof = TorqueProfile("doublet", np.array([0.3, 0.4, np.sqrt(0.75)]), 0.033, t0 + 10.0, pulse_s=6.0,
                         route="external")
    v = load_vehicle("predictive", damping_ratio=0.0)
    lin = state_space(v)
    kp, kd = gains()
    loop = closed_loop(lin, pd_gain(lin, kp, kd, v.wheel_axes), dt)
    N = lin.n_wheels
    U = np.zeros((loop.ninputs, n + 1))
    for k in range(n):
        U[N:N + 3, k] = prof.torque_body_nm(t0 + k * dt + 0.5 * dt)
    y = control.forced_response(loop, np.arange(n + 1) * dt, U).outputs
    theta = y[0:3].T                               # about X, Y, Z: roll, yaw, pitch
    lin_euler = np.column_stack([theta[:, 0], theta[:, 2], theta[:, 1]])
    lin_tips = y[6 + N:].T.reshape(n + 1, -1, 3)
    p = plant_params(vehicle={"damping_ratio": 0.0}, plant={"t_start_s": t0})
    forced = simulate(PlantModel(p), dt, n, adcs_controller(CONFIG, dt), prof)
    free = simulate(PlantModel(p), dt, n, adcs_controller(CONFIG, dt), None)
    euler = forced.euler_rad - free.euler_rad
    tips = forced.tip_deflection_body_m - free.tip_deflection_body_m
    for i in range(3):
        peak = np.abs(lin_euler[:, i]).max()
        assert peak > 5e-6                          # every axis moves
        assert np.abs(euler[:, i] - lin_euler[:, i]).max() < 1e-3 * peak, i
    assert np.abs(tips - lin_tips).max() < 1e-3 * np.abs(lin_tips).max()
