"""Flight software: eq. 28 control law and wheel allocation with limits."""
import numpy as np
import pytest

from marsis_adcs.allocation import WheelConfig, allocate
from marsis_adcs.config import ConfigError
from marsis_adcs.control_law import Gains, NadirHoldLaw
from marsis_sim.physics.frames import dcm, from_euler_zxy


def test_gains_are_table3(adcs_p):
    g = Gains.from_dict(adcs_p)
    np.testing.assert_allclose(g.kp_nm_per_rad, [170.28, 47.300, 170.28])   # X roll, Y yaw, Z pitch
    np.testing.assert_allclose(g.kd_nms_per_rad, [395.82, 109.95, 395.82])


def test_pd_plus_feedforward_small_angles(adcs_p):
    law = NadirHoldLaw.from_dict(adcs_p)
    roll, pitch, yaw = 1e-4, -2e-4, 3e-4
    q = from_euler_zxy(roll, pitch, yaw)
    nu_dot, nu_ddot = 1.2e-3, 4e-7
    w = np.array([1e-5, -2e-5, nu_dot + 3e-5])
    out = law.compute(q, w, nu_dot, nu_ddot)
    z_body = dcm(q).T @ [0, 0, 1]           # LVLH z (orbit normal) seen in body axes
    expected = (-np.array([170.28 * roll, 47.3 * yaw, 170.28 * pitch])
                + np.array([395.82, 109.95, 395.82]) * (nu_dot * z_body - w)
                + 1230.86 * nu_ddot * z_body)
    np.testing.assert_allclose(out.torque_body_nm, expected, rtol=2e-3, atol=1e-8)
    assert out.attitude_error_angle_rad == pytest.approx(np.sqrt(roll**2 + pitch**2 + yaw**2), rel=1e-3)


def test_rejects_nan_and_bad_quaternion(adcs_p):
    law = NadirHoldLaw.from_dict(adcs_p)
    with pytest.raises(ValueError, match="omega_body_mci_rad_s"):
        law.compute([0, 0, 0, 1.0], [np.nan, 0, 0], 0.0, 0.0)
    with pytest.raises(ValueError, match="norm"):
        law.compute([0, 0, 0, 2.0], [0, 0, 0], 0.0, 0.0)


def test_missing_gain_names_the_field(adcs_p):
    del adcs_p["gains"]["yaw"]["kd_nms_per_rad"]
    with pytest.raises(ConfigError, match="gains.yaw.kd_nms_per_rad"):
        Gains.from_dict(adcs_p)
    adcs_p["gains"]["yaw"]["kd_nms_per_rad"] = -1.0
    with pytest.raises(ConfigError, match=r"gains.yaw.kd_nms_per_rad.*\[0.0, 1000000.0\]"):
        Gains.from_dict(adcs_p)


def three_wheels(adcs_p):
    return WheelConfig.from_dict(adcs_p)


def test_orthogonal_allocation_and_sign(adcs_p):
    cfg = three_wheels(adcs_p)
    a = allocate(cfg, np.array([0.1, -0.2, 0.3]), np.zeros(3), 0.01)
    np.testing.assert_allclose(a.motor_torque_nm, [-0.1, 0.2, -0.3])   # bus gets -u a_i
    np.testing.assert_allclose(a.torque_body_nm, [0.1, -0.2, 0.3])
    assert not a.torque_limited.any() and not a.momentum_limited.any()


def skewed_four(max_torque_nm=1.0):
    beta = np.deg2rad(54.7356)   # pyramid: equal share of every axis
    axes = np.array([[np.sin(beta) * np.cos(az), np.sin(beta) * np.sin(az), np.cos(beta)]
                     for az in np.deg2rad([45, 135, 225, 315])])
    return WheelConfig(axes.T, max_torque_nm, 10.0)


def test_four_skewed_wheels_minimum_norm():
    cfg = skewed_four()
    tau = np.array([0.05, -0.03, 0.08])
    a = allocate(cfg, tau, np.zeros(4), 0.01)
    np.testing.assert_allclose(a.torque_body_nm, tau, atol=1e-14)
    # minimum norm: u lies in the row space of A (orthogonal to the null space)
    null = np.linalg.svd(cfg.axes_body)[2][-1]
    assert abs(null @ a.motor_torque_nm) < 1e-14
    np.testing.assert_allclose(a.motor_torque_nm, -np.linalg.pinv(cfg.axes_body) @ tau, atol=1e-15)


def test_four_wheels_redistribute_when_one_saturates():
    cfg = skewed_four()
    tau = np.array([0.0, 0.0, 0.3])
    h = np.zeros(4)
    h[0] = -10.0                                  # wheel 0 at its limit in the driven direction
    a = allocate(cfg, tau, h, 0.01)
    assert a.momentum_limited[0] and not a.momentum_limited[1:].any()
    assert a.motor_torque_nm[0] == 0.0
    np.testing.assert_allclose(a.torque_body_nm, tau, atol=1e-14)   # the other three take over
    c = np.cos(np.deg2rad(54.7356))
    np.testing.assert_allclose(a.motor_torque_nm, [0, -0.3 / (2 * c), 0, -0.3 / (2 * c)], rtol=1e-5, atol=1e-15)


def test_four_wheels_torque_limit_reports_shortfall():
    cfg = skewed_four(max_torque_nm=0.1)
    a = allocate(cfg, np.array([0.0, 0.0, 0.6]), np.zeros(4), 0.01)
    assert a.torque_limited.all()
    np.testing.assert_allclose(a.motor_torque_nm, [-0.1] * 4)
    assert a.torque_body_nm[2] == pytest.approx(4 * 0.1 * np.cos(np.deg2rad(54.7356)), rel=1e-6)


def test_three_wheels_torque_limit_clips_and_reports(adcs_p):
    cfg = three_wheels(adcs_p)
    a = allocate(cfg, np.array([0.0, 0.0, 2.5]), np.zeros(3), 0.01)
    np.testing.assert_allclose(a.motor_torque_nm, [0, 0, -1.0])
    assert list(a.torque_limited) == [False, False, True]
    a = allocate(cfg, np.array([0.0, 0.0, -0.5]), np.array([0, 0, 9.999]), 0.01)
    assert a.motor_torque_nm[2] == pytest.approx(0.1) and a.momentum_limited[2]


def test_large_angle_attitude_passes_the_norm_check_and_quaternion_inverse_is_general(adcs_p):
    """A valid unit quaternion far from identity (106 deg about yaw) is accepted (the norm
    check uses every component) and gives the eigenaxis error back; the inverse holds for a
    quaternion of any norm (q q^-1 = identity)."""
    from marsis_adcs.attitude import quat_inverse, quat_product
    law = NadirHoldLaw.from_dict(adcs_p)
    out = law.compute([0.0, 0.8, 0.0, 0.6], [0, 0, 0], 0.0, 0.0)
    np.testing.assert_allclose(out.attitude_error_rad, [0, -2 * np.arctan2(0.8, 0.6), 0], atol=1e-12)
    q = (0.3, -1.2, 0.5, 2.0)
    np.testing.assert_allclose(quat_product(q, quat_inverse(q)), [0, 0, 0, 1], atol=1e-15)


def test_feedforward_defaults_on_and_is_checked(adcs_p):
    del adcs_p["control"]
    assert NadirHoldLaw.from_dict(adcs_p).feedforward is True
    adcs_p["control"] = {"feedforward": "yes"}
    with pytest.raises(ConfigError, match="control.feedforward"):
        NadirHoldLaw.from_dict(adcs_p)


@pytest.mark.parametrize("axes, match", [
    ([1, 0, 0, 0, 1, 0], "3 values per wheel, at least 3 wheels"),        # two wheels
    ([1, 0, 0, 0, 1, 0, 0, 0, 2.0], "unit vectors"),
    ([1, 0, 0, 0, 1, 0, 0.6, 0.8, 0], "span 3-D space"),                   # coplanar
])
def test_wheel_configuration_errors_name_the_field(adcs_p, axes, match):
    adcs_p["wheels"]["axes_body"] = axes
    with pytest.raises(ConfigError, match=r"wheels.axes_body.*" + match):
        WheelConfig.from_dict(adcs_p)


def test_allocation_rejects_a_malformed_request_and_reports_boolean_flags(adcs_p):
    cfg = three_wheels(adcs_p)
    with pytest.raises(ValueError, match="tau_body_nm must be 3 finite values"):
        allocate(cfg, np.array([0.1, 0.2]), np.zeros(3), 0.1)
    with pytest.raises(ValueError, match="wheel_momentum_nms"):
        allocate(cfg, np.zeros(3), np.array([0.0, np.inf, 0.0]), 0.1)
    a = allocate(cfg, np.array([0.01, 0.0, 0.0]), np.zeros(3), 0.1)
    assert a.torque_limited.dtype == bool and a.momentum_limited.dtype == bool


def test_the_batch_eigenaxis_error_takes_the_short_way_as_one_spacecraft_does():
    """A campaign's batch (arrays of cases) gives each case's error as the one-spacecraft path:
    the same rotation vector, the angle in [0, pi], also for quaternions with a negative scalar
    part (the same attitude, the long way round if not flipped)."""
    import numpy as np
    from marsis_adcs.attitude import eigenaxis_error
    rng = np.random.default_rng(4)
    q_est = rng.normal(size=(64, 4))
    q_est /= np.linalg.norm(q_est, axis=1)[:, None]
    q_cmd = np.tile([0.0, 0.0, 0.0, 1.0], (64, 1))
    assert (q_est[:, 3] < 0).sum() > 10 and (q_est[:, 3] > 0).sum() > 10
    vec, ang = eigenaxis_error(tuple(q_est.T), tuple(q_cmd.T))
    for b in range(64):
        v1, a1 = eigenaxis_error(tuple(q_est[b].tolist()), (0.0, 0.0, 0.0, 1.0))
        assert float(ang[b]) == a1 and 0.0 <= a1 <= np.pi
        assert [float(vec[i][b]) for i in range(3)] == list(v1)
