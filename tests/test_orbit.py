"""Keplerian orbit: vis-viva, period, LVLH frame, against closed-form references."""
import numpy as np
import pytest

from marsis_sim.physics.orbit import KeplerOrbit, OrbitParams

from conftest import plant_params

MU, RM = 4.282837e13, 3389500.0


def orbit():
    return KeplerOrbit(OrbitParams.from_dict(plant_params()))


def test_periapsis_speed_from_vis_viva_and_period():
    o = orbit()
    rp, ra = RM + 250e3, RM + 15000e3
    a = (rp + ra) / 2
    s = o.sample(o.p.t_periapsis_s)
    assert s.radius_m == pytest.approx(rp, rel=1e-14)
    v_visviva = np.sqrt(MU * (2 / rp - 1 / a))
    assert np.linalg.norm(s.v_mci_m_s) == pytest.approx(v_visviva, rel=1e-13)
    assert v_visviva == pytest.approx(4432.49, abs=0.01)   # hand-computed for 250 x 15000 km
    assert o.period_s == pytest.approx(2 * np.pi * np.sqrt(a**3 / MU), rel=1e-14)
    assert o.period_s / 3600 == pytest.approx(9.749, abs=0.001)  # hand-computed
    assert s.true_anomaly_rad == pytest.approx(0.0, abs=1e-14)
    assert s.lvlh_rate_rad_s == pytest.approx(v_visviva / rp, rel=1e-13)
    assert s.lvlh_accel_rad_s2 == pytest.approx(0.0, abs=1e-18)


def test_orbit_satisfies_two_body_equation_and_energy():
    o = orbit()
    for t in (-3000.0, 0.0, 77.0, 9000.0):
        h = 1.0
        r0, r1, r2 = (o.sample(t + k * h).r_mci_m for k in (-1, 0, 1))
        acc = (r0 - 2 * r1 + r2) / h**2
        np.testing.assert_allclose(acc, -MU * r1 / np.linalg.norm(r1) ** 3, rtol=1e-6)
        s = o.sample(t)
        energy = 0.5 * s.v_mci_m_s @ s.v_mci_m_s - MU / s.radius_m
        assert energy == pytest.approx(-MU / (2 * o.a), rel=1e-13)
        # LVLH: y nadir, z orbit normal, right-handed and orthonormal
        C = s.C_mci_lvlh
        np.testing.assert_allclose(C.T @ C, np.eye(3), atol=1e-14)
        assert np.linalg.det(C) == pytest.approx(1.0)
        np.testing.assert_allclose(C[:, 1], -s.r_mci_m / s.radius_m, atol=1e-15)
        # numerical derivative of the true anomaly equals the LVLH rate
        h = 1e-2
        nu = [o.sample(t + k * h).true_anomaly_rad for k in (-1, 1)]
        assert (nu[1] - nu[0]) / (2 * h) == pytest.approx(s.lvlh_rate_rad_s, rel=1e-7)
        rate = [o.sample(t + k * h).lvlh_rate_rad_s for k in (-1, 1)]
        assert (rate[1] - rate[0]) / (2 * h) == pytest.approx(s.lvlh_accel_rad_s2, rel=1e-6, abs=1e-16)


@pytest.mark.parametrize("theta_deg", [-20.0, 5.0, 30.0])
def test_gravity_gradient_pitch_torque_closed_form(theta_deg):
    """Body pitched by theta from LVLH (y nadir): tau_z = 3 mu / r^3 (J_y - J_x) sin(theta)
    cos(theta) in size, and restoring when the nadir axis has the least inertia (the classical
    pitch libration); the plant's scalar form equals the vector form to round-off."""
    from marsis_sim.physics.frames import axis_angle, dcm, qmul
    from marsis_sim.physics.orbit import gravity_gradient_torque_q
    o = orbit()
    s = o.sample(50.0)
    J = np.diag([1200.0, 300.0, 1400.0])
    th = np.deg2rad(theta_deg)
    q = qmul(s.q_mci_to_lvlh, axis_angle([0, 0, 1], th))
    tau = gravity_gradient_torque_q(o.p.mu_m3_s2, s.r_mci_m, q, J.tolist())
    ref = 3 * o.p.mu_m3_s2 / s.radius_m**3 * (J[1, 1] - J[0, 0]) * np.sin(th) * np.cos(th)
    assert abs(tau[0]) + abs(tau[1]) < 1e-12 * abs(ref)
    assert abs(tau[2]) == pytest.approx(abs(ref), rel=1e-12)
    assert np.sign(tau[2]) == -np.sign(th)                      # restoring: J_y < J_x
    r_b = dcm(q).T @ s.r_mci_m                                   # the vector form, written again
    u = r_b / np.linalg.norm(r_b)
    vec = 3 * o.p.mu_m3_s2 / np.linalg.norm(r_b) ** 3 * np.cross(u, J @ u)
    np.testing.assert_allclose(tau, vec, rtol=1e-12, atol=1e-12 * abs(ref))


def test_orbit_position_on_the_conic_of_its_true_anomaly():
    """The position (from the eccentric anomaly) against the polar conic equation
    r = a (1 - e^2) / (1 + e cos nu) along (cos nu, sin nu) of the perifocal frame."""
    o = orbit()
    for t in (0.0, 13.3, 50.0, 2000.0, 20000.0):
        s = o.sample(t)
        nu = s.true_anomaly_rad
        r = o.a * (1 - o.e**2) / (1 + o.e * np.cos(nu))
        ref = o.C_mci_pqw @ (r * np.array([np.cos(nu), np.sin(nu), 0.0]))
        np.testing.assert_allclose(o.position_mci(t), ref, rtol=1e-13, atol=1e-6)
        assert s.radius_m == pytest.approx(r, rel=1e-13)


def test_solar_pressure_torque_is_off_by_default_and_matches_its_closed_form():
    from marsis_sim.physics.frames import axis_angle
    from marsis_sim.physics.plant_model import PlantModel
    m = PlantModel(plant_params(plant={"gravity_gradient": False}))
    assert m.solar is None and np.all(np.asarray(m.external_torque(0.0, m.x[0:4])) == 0.0)
    sp = {"enabled": True, "area_m2": 10.0, "reflectivity": 0.5, "cp_offset_body_m": [0.0, 0.0, 0.3],
          "sun_direction_mci": [1.0, 0.0, 0.0], "sun_distance_au": 1.5}
    m = PlantModel(plant_params(plant={"gravity_gradient": False, "solar_pressure": sp}))
    q = axis_angle([0, 0, 1], 0.0)                       # body = MCI: the sun along body x
    tau = m.external_torque(0.0, q)
    F = 4.56e-6 / 1.5**2 * 1.5 * 10.0                    # pushes along -x
    np.testing.assert_allclose(tau, [0.0, -0.3 * F, 0.0], rtol=1e-12, atol=1e-18)


@pytest.mark.parametrize("ecc", [0.0, 0.1, 0.568, 0.9, 0.97])
def test_kepler_equation_solved_to_round_off_over_the_whole_orbit(ecc):
    """The eccentric anomaly satisfies E - e sin E = M to 3 ulp of E, at every mean anomaly
    (periapsis, apoapsis and both sides of them), for near-circular to very eccentric orbits."""
    from marsis_sim.physics.orbit import KeplerOrbit, OrbitParams
    rp = 3.3895e6 + 3.0e5
    ra = rp * (1 + ecc) / (1 - ecc)
    o = KeplerOrbit(OrbitParams(MU, 3.3895e6, rp - 3.3895e6, ra - 3.3895e6, 0.0, 0.0, 0.0, 0.0))
    assert o.e == pytest.approx(ecc, abs=1e-12)
    for t in np.linspace(-0.5, 0.5, 401) * o.period_s:
        E = o.eccentric_anomaly(t)
        M = (o.n * t + np.pi) % (2 * np.pi) - np.pi
        assert abs(E - o.e * np.sin(E) - M) <= 3 * np.spacing(max(1.0, abs(E)))      # 3 ulp


@pytest.mark.parametrize("raan, argp, inc", [(35.0, 120.0, 86.35), (-70.0, 10.0, 25.0)])
def test_position_and_velocity_for_any_orientation_of_the_orbit(raan, argp, inc):
    """With every orientation angle non-zero (so that each entry of the perifocal rotation
    matters): the position lies at the conic's radius along the direction (cos nu, sin nu) of
    the perifocal axes, and the velocity is the position's time derivative (central
    difference over 1 ms: measured 7e-10 relative, round-off of the difference; tolerance 1e-8)."""
    p = plant_params(orbit={"raan_deg": raan, "arg_periapsis_deg": argp, "inclination_deg": inc})
    o = KeplerOrbit(OrbitParams.from_dict(p))
    P, Q = o.C_mci_pqw[:, 0], o.C_mci_pqw[:, 1]
    for t in (0.0, 777.0, 9000.0):
        s = o.sample(t)
        nu = s.true_anomaly_rad
        r = o.a * (1 - o.e**2) / (1 + o.e * np.cos(nu))
        np.testing.assert_allclose(s.r_mci_m, r * (np.cos(nu) * P + np.sin(nu) * Q), rtol=1e-12, atol=1e-5)
        h = 1e-3
        fd = (np.array(o.position_mci(t + h)) - np.array(o.position_mci(t - h))) / (2 * h)
        np.testing.assert_allclose(s.v_mci_m_s, fd, rtol=0, atol=1e-8 * np.linalg.norm(fd))


def test_gravity_gradient_with_products_of_inertia_equals_the_vector_form():
    """A full inertia matrix (products of inertia) at an oblique attitude: the scalar form used
    by the plant equals 3 mu / r^3 u x (J u) to round-off."""
    from marsis_sim.physics.frames import axis_angle, dcm
    from marsis_sim.physics.orbit import gravity_gradient_torque_q
    o = orbit()
    s = o.sample(30.0)
    J = np.array([[1200.0, 35.0, -20.0], [35.0, 300.0, 15.0], [-20.0, 15.0, 1400.0]])
    q = axis_angle([0.3, -0.5, 0.8], 0.7)
    tau = np.array(gravity_gradient_torque_q(o.p.mu_m3_s2, s.r_mci_m, q, J.tolist()))
    r_b = dcm(q).T @ s.r_mci_m
    u = r_b / np.linalg.norm(r_b)
    ref = 3 * o.p.mu_m3_s2 / np.linalg.norm(r_b) ** 3 * np.cross(u, J @ u)
    np.testing.assert_allclose(tau, ref, rtol=1e-12, atol=1e-14 * np.abs(ref).max())


@pytest.mark.parametrize("raan, argp, inc", [(35.0, 120.0, 86.35), (-70.0, 10.0, 25.0), (200.0, -75.0, 150.0)])
def test_perifocal_frame_equals_the_three_rotations_built_independently(raan, argp, inc):
    """The perifocal-to-MCI matrix is Rz(raan) Rx(inc) Rz(argp) (intrinsic Z-X-Z, Vallado
    eq. 2-105), built here by scipy's Rotation rather than by the closed-form entries the
    orbit uses; measured 1e-16 apart (tolerance 1e-13). The position test above takes the
    perifocal axes from the orbit itself and cannot see a wrong entry."""
    from scipy.spatial.transform import Rotation
    p = plant_params(orbit={"raan_deg": raan, "arg_periapsis_deg": argp, "inclination_deg": inc})
    o = KeplerOrbit(OrbitParams.from_dict(p))
    ref = Rotation.from_euler("ZXZ", [raan, inc, argp], degrees=True).as_matrix()
    np.testing.assert_allclose(o.C_mci_pqw, ref, rtol=0, atol=1e-13)
