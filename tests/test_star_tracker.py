"""The star tracker model by its statistics: its error about each of its axes has the stated
mean (the bias) and spread (cross-boresight and about-boresight noise, chi-square bounds), its
low-frequency error the stated amplitude and period; it gives no valid measurement while the
Sun or the Mars disc is inside its exclusion, and valid ones just outside; its mounting puts
its boresight where stated."""
import dataclasses
import math

import numpy as np
import pytest
from scipy.stats import chi2

from marsis_sim.params import ParameterError, node_parameters
from marsis_sim.physics.frames import axis_angle, dcm, qconj, qmul
from marsis_sim.sensors.star_tracker import StarTracker, StarTrackerParams

from conftest import CONFIG

MARS_R = 3389.5e3


def params(name="str_a", **changes) -> StarTrackerParams:
    p = StarTrackerParams.from_dict(node_parameters(CONFIG / "sensors.yaml", "sensors"), name)
    return dataclasses.replace(p, **changes)


def errors(st: StarTracker, n: int, q_mb) -> np.ndarray:
    """The measured frame's rotation from the true one (tracker axes) over ``n`` samples."""
    far = np.array([0.0, 0.0, 1e9])                  # Mars far away, the Sun off the boresight
    sun = np.array([0.0, 0.0, 1.0])
    q_true = qmul(q_mb, st.q_bs)
    out = []
    for k in range(n):
        m = st.measure(k, 0.0, q_mb, far, sun, MARS_R)
        assert m.valid
        d = qmul(qconj(q_true), m.q_mci_to_st)
        d = d if d[3] >= 0 else -d
        out.append(2 * d[:3])
    return np.array(out)


def test_the_error_has_the_stated_bias_and_spreads():
    p = params(low_frequency_rad=np.zeros(3))
    st = StarTracker(p)
    q_mb = axis_angle([0.3, -0.2, 0.9], 0.7)
    e = errors(st, 20000, q_mb)
    n = e.shape[0]
    sig = np.array([p.noise_cross_boresight_rad, p.noise_cross_boresight_rad, p.noise_about_boresight_rad])
    assert np.all(np.abs(e.mean(axis=0) - p.bias_rad) < 4 * sig / np.sqrt(n)), (e.mean(axis=0), p.bias_rad)
    lo, hi = chi2.ppf([0.0005, 0.9995], n - 1) / (n - 1)
    for i in range(3):
        assert lo <= e[:, i].var(ddof=1) / sig[i] ** 2 <= hi, (i, e[:, i].std(), sig[i])
    assert e[:, 2].std() > 5 * e[:, 0].std()          # the roll about the boresight is the worst


def test_the_low_frequency_error_has_its_amplitude_and_period():
    p = params(noise_cross_boresight_rad=0.0, noise_about_boresight_rad=0.0, bias_rad=np.zeros(3))
    st = StarTracker(p)
    for frac, s in ((0.25, 1.0), (0.5, 0.0), (0.75, -1.0)):
        e = st.error_rad(0, frac * p.low_frequency_period_s)
        np.testing.assert_allclose(e, s * p.low_frequency_rad, atol=1e-18)


def test_the_mounting_puts_the_boresight_where_stated():
    for name in ("str_a", "str_b"):
        p = params(name)
        C = dcm(p.q_body_to_st())
        np.testing.assert_allclose(C[:, 2], p.boresight_body, atol=1e-15)
        np.testing.assert_allclose(C.T @ C, np.eye(3), atol=1e-15)


def test_the_sun_and_the_mars_disc_exclude_a_measurement():
    p = params()
    st = StarTracker(p)
    q_mb = np.array([0.0, 0.0, 0.0, 1.0])              # body = MCI
    bore = p.boresight_body
    far = np.array([0.0, 0.0, 1e12])
    side = np.cross(bore, [0.0, 0.0, 1.0])
    side /= np.linalg.norm(side)

    def sun_at(angle):
        return math.cos(angle) * bore + math.sin(angle) * side
    inside, outside = p.sun_exclusion_rad - 1e-3, p.sun_exclusion_rad + 1e-3
    assert st.measure(0, 0.0, q_mb, far, sun_at(inside), MARS_R).why == "sun"
    assert st.measure(0, 0.0, q_mb, far, sun_at(outside), MARS_R).valid
    # Mars: the spacecraft 10 000 km from its centre, the disc's edge at the field's edge plus margin
    d = 1e7
    disc = math.asin(MARS_R / d)
    edge = disc + p.field_of_view_rad + p.mars_exclusion_margin_rad
    sun = -bore                                       # the Sun behind
    for off, valid in ((edge - 1e-3, False), (edge + 1e-3, True)):
        to_mars = math.cos(off) * bore + math.sin(off) * side
        m = st.measure(0, 0.0, q_mb, -d * to_mars, sun, MARS_R)
        assert m.valid is valid and m.why == ("" if valid else "mars"), off


def test_bad_figures_are_one_clear_line():
    p = node_parameters(CONFIG / "sensors.yaml", "sensors")
    p["star_trackers"]["str_a"]["boresight_body"] = [1.0, 1.0, 0.0]
    with pytest.raises(ParameterError, match="str_a.boresight_body' must be a unit vector"):
        StarTrackerParams.from_dict(p, "str_a")
    p = node_parameters(CONFIG / "sensors.yaml", "sensors")
    p["star_trackers"]["str_b"]["update_rate_hz"] = 0.0
    with pytest.raises(ParameterError, match=r"str_b.update_rate_hz' = 0.0 is outside the allowed range"):
        StarTrackerParams.from_dict(p, "str_b")
