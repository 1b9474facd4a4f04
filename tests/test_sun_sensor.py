"""The coarse sun sensor: the angle of its measured Sun line from the true one has the spread its
noise gives (a two-axis Gaussian: mean square 2 sigma^2, chi-square bounds) and no bias; nothing
outside its field of view or in Mars's shadow, valid just inside and just out of it."""
import dataclasses
import math

import numpy as np
import pytest
from scipy.stats import chi2

from marsis_sim.params import ParameterError, node_parameters
from marsis_sim.physics.frames import axis_angle, dcm
from marsis_sim.sensors.sun_sensor import SunSensor, SunSensorParams

from conftest import CONFIG

R = 3389.5e3


def params(name="css_plus_x", **changes):
    return dataclasses.replace(SunSensorParams.from_dict(node_parameters(CONFIG / "sensors.yaml", "sensors"), name),
                               **changes)


def test_the_noise_has_its_spread_and_no_bias():
    p = params()
    ss = SunSensor(p)
    q = axis_angle([0.0, 0.0, 1.0], 0.4)                      # the Sun 0.4 rad off the boresight
    sun = np.array([1.0, 0.0, 0.0])
    s_true = dcm(q).T @ sun
    n = 4000
    m = np.array([ss.measure(k, q, [0.0, 0.0, 1e9], sun, R).sun_body for k in range(n)])
    ang = np.arccos(np.clip(m @ s_true, -1, 1))
    lo, hi = chi2.ppf([0.0005, 0.9995], 2 * n) / n
    assert lo <= np.sum(ang ** 2) / (n * p.noise_rad ** 2) <= hi
    mean = m.mean(axis=0)
    assert math.degrees(math.acos(min(1.0, float(mean @ s_true) / np.linalg.norm(mean)))) < 4 * math.degrees(
        p.noise_rad) / math.sqrt(n)


def test_the_field_of_view_and_the_shadow():
    p = params(noise_rad=0.0)
    ss = SunSensor(p)
    far = np.array([0.0, 0.0, 1e9])
    for off, valid in ((p.half_field_of_view_rad - 1e-3, True), (p.half_field_of_view_rad + 1e-3, False)):
        sun = np.array([math.cos(off), math.sin(off), 0.0])
        m = ss.measure(0, [0.0, 0.0, 0.0, 1.0], far, sun, R)
        assert m.valid is valid and m.why == ("" if valid else "field_of_view")
    sun = np.array([1.0, 0.0, 0.0])
    behind = np.array([-2 * R, R - 1e3, 0.0])                   # in the shadow, 1 km inside its edge
    assert ss.measure(0, [0.0, 0.0, 0.0, 1.0], behind, sun, R).why == "eclipse"
    assert ss.measure(0, [0.0, 0.0, 0.0, 1.0], behind + [0.0, 2e3, 0.0], sun, R).valid
    assert ss.measure(0, [0.0, 0.0, 0.0, 1.0], -behind, sun, R).valid              # the day side


def test_bad_figures_are_one_clear_line():
    p = node_parameters(CONFIG / "sensors.yaml", "sensors")
    p["sun_sensors"]["css_minus_x"]["half_field_of_view_deg"] = 120.0
    with pytest.raises(ParameterError, match=r"css_minus_x.half_field_of_view_deg' = 120.0 is outside the allowed"):
        SunSensorParams.from_dict(p, "css_minus_x")
