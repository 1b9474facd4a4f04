"""The sensors stepped with the control period: the gyros' samples fill each period, the star
trackers' measurements come at their rate, tagged when taken and delivered their latency
later; a tracker facing the Sun gives invalid ones; the sun sensors come at theirs; a rate that
does not fit the control period is one clear line."""
import numpy as np
import pytest

from marsis_sim.params import ParameterError, node_parameters
from marsis_sim.physics.frames import axis_angle, qmul
from marsis_sim.sensors.suite import SensorSuite

from conftest import CONFIG

DT = 0.1
W = np.array([0.0, 0.0, 1.06e-3])


def params():
    return node_parameters(CONFIG / "sensors.yaml", "sensors")


def run(p, seconds=10.0, sun=(0.0, 0.0, 1.0)):
    s = SensorSuite(p, DT, 3389.5e3, sun)
    q0 = np.array([0.0, 0.0, 0.0, 1.0])
    out = []
    for k in range(int(round(seconds / DT))):
        t1 = (k + 1) * DT
        out.append((k, s.step(k, t1, W, W, qmul(q0, axis_angle(W, float(np.linalg.norm(W)) * t1)),
                              [0.0, 0.0, 1e12])))
    return s, out


def test_rates_tags_and_deliveries():
    p = params()
    s, out = run(p)
    gyro = [g for _, r in out for g in r.gyro]
    assert len(gyro) == 100
    np.testing.assert_allclose([t for t, _ in gyro], np.arange(1, 101) * DT, atol=1e-12)
    total = np.sum([d for _, d in gyro], axis=0)
    np.testing.assert_allclose(total[2], 10.0 * 1.06e-3, rtol=1e-3)        # the turn, within the gyro errors
    got = [(k, name, m) for k, r in out for name, m in r.trackers]
    lat = p["star_trackers"]["str_a"]["latency_s"]
    for k, name, m in got:
        assert k == SensorSuite.delivery_step(m.t_s, lat, DT), (k, m.t_s)
        assert m.valid
    tags = sorted({round(m.t_s, 9) for _, _, m in got})
    np.testing.assert_allclose(tags, np.arange(1, 20) * 0.5)              # 2 Hz; the one at 10 s still on its way
    assert sum(1 for _, n, _ in got if n == "str_a") == 19
    sun = [x for _, r in out for x in r.sun]
    assert len(sun) == 2 * 20


def test_a_tracker_facing_the_sun_is_not_valid():
    p = params()
    bore = np.array(p["star_trackers"]["str_a"]["boresight_body"])
    _, out = run(p, 3.0, sun=bore)
    a = [m for _, r in out for name, m in r.trackers if name == "str_a"]
    assert a and all(not m.valid and m.why == "sun" for m in a)
    b = [m for _, r in out for name, m in r.trackers if name == "str_b"]
    assert b and all(m.valid for m in b)


def test_a_rate_that_does_not_fit_the_period_is_one_line():
    p = params()
    p["star_trackers"]["str_b"]["update_rate_hz"] = 3.0
    with pytest.raises(ParameterError, match=r"star tracker str_b: its period 0.333333 s must be a whole number of "
                                             r"control periods of 0.1 s"):
        SensorSuite(p, DT, 3389.5e3, [0, 0, 1])
