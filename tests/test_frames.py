"""Quaternion, DCM and Euler conventions of the truth model and of the flight software."""
import numpy as np
import pytest

from marsis_sim.physics.frames import (axis_angle, dcm, euler_zxy, from_dcm, from_euler_zxy,
                               qmul, cross3)
from marsis_adcs.attitude import eigenaxis_error, quat_product, rotate_to_body

rng = np.random.default_rng(1)


def rand_q():
    q = rng.normal(size=4)
    return q / np.linalg.norm(q)


def test_scalar_last_and_active_rotation():
    q = axis_angle([0, 0, 1], np.pi / 2)          # LVLH -> body: +90 deg about z
    np.testing.assert_allclose(q, [0, 0, np.sqrt(0.5), np.sqrt(0.5)], atol=1e-15)
    # body x axis expressed in LVLH is LVLH y: v_lvlh = R v_body
    np.testing.assert_allclose(dcm(q) @ [1, 0, 0], [0, 1, 0], atol=1e-15)


def test_composition_matches_matrix_product():
    for _ in range(20):
        p, q = rand_q(), rand_q()
        np.testing.assert_allclose(dcm(qmul(p, q)), dcm(p) @ dcm(q), atol=1e-14)
        np.testing.assert_allclose(from_dcm(dcm(p)), p * np.sign(p[3]), atol=1e-14)


def test_flight_software_math_agrees_with_truth_model():
    for _ in range(20):
        p, q = rand_q(), rand_q()
        np.testing.assert_allclose(quat_product(p, q), qmul(p, q), atol=1e-15)
        v = rng.normal(size=3)
        np.testing.assert_allclose(rotate_to_body(p, v), dcm(p).T @ v, atol=1e-14)
        np.testing.assert_allclose(cross3(p[:3], v), np.cross(p[:3], v), atol=1e-15)


def test_euler_zxy_round_trip_and_axis_names():
    for roll, pitch, yaw in [(0.1, -0.7, 0.3), (-1.2, 2.5, -3.0), (0.0, 0.2, 0.0)]:
        q = from_euler_zxy(roll, pitch, yaw)
        np.testing.assert_allclose(euler_zxy(q), (roll, pitch, yaw), atol=1e-12)
    # a pure rotation about body Z is pitch, about X roll, about Y yaw (paper axes)
    assert euler_zxy(axis_angle([0, 0, 1], 0.01)) == pytest.approx((0, 0.01, 0), abs=1e-15)
    assert euler_zxy(axis_angle([1, 0, 0], 0.01)) == pytest.approx((0.01, 0, 0), abs=1e-15)
    assert euler_zxy(axis_angle([0, 1, 0], 0.01)) == pytest.approx((0, 0, 0.01), abs=1e-15)


def test_eigenaxis_error_is_the_rotation_back_to_command():
    q_est = axis_angle([0, 0, 1], 0.3)
    e, ang = eigenaxis_error(q_est, np.array([0, 0, 0, 1.0]))
    np.testing.assert_allclose(e, [0, 0, -0.3], atol=1e-15)
    assert ang == pytest.approx(0.3)
    # shorter way round: 350 deg about x is -10 deg
    e, ang = eigenaxis_error(axis_angle([1, 0, 0], np.deg2rad(350)), np.array([0, 0, 0, 1.0]))
    np.testing.assert_allclose(e, [np.deg2rad(10), 0, 0], atol=1e-14)
    # applying the error rotation to the estimate gives the command
    q_est, q_cmd = rand_q(), rand_q()
    e, ang = eigenaxis_error(q_est, q_cmd)
    q = qmul(q_est, axis_angle(np.asarray(e) / ang, ang))
    assert abs(abs(np.dot(q, q_cmd)) - 1) < 1e-12


@pytest.mark.parametrize("q", [[0.0, 0.0, 0.0, 0.0], [np.nan, 0.0, 0.0, 1.0], [np.inf, 0.0, 0.0, 1.0]])
def test_a_quaternion_that_has_no_direction_is_refused(q):
    """Zero or non-finite: no rotation to normalise to; a clear error, never NaNs downstream."""
    from marsis_sim.physics.frames import qnormalize
    with pytest.raises(ValueError, match="cannot be normalised"):
        qnormalize(q)
