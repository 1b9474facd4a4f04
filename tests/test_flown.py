"""The flown sensors through ROS (``sensors: flown``): the sensors node's gyro samples
(sensor_msgs/Imu) and star tracker measurements (each stamped when taken, delivered its
latency later), the flight software's on-board estimate (AttitudeEstimate) and its control on
it; the node's readings are the sensor library's fed the recorded truth, and the software's
estimates those of its navigation library fed the recorded readings, to the bit."""
from __future__ import annotations

import numpy as np
import pytest
import yaml

from conftest import CONFIG, ROOT

pytestmark = pytest.mark.integration
DT, SECONDS = 0.1, 20.0


@pytest.fixture(scope="module")
def flown(tmp_path_factory):
    from marsis_sim.bag.dataset import open_bag
    from marsis_sim.launch import Scenario, run_scenario
    tmp = tmp_path_factory.mktemp("flown")
    d = yaml.safe_load((ROOT / "ros_ws/scenarios/flown_closed_loop_flex_2pct.yaml").read_text())
    d.update(duration_s=SECONDS, params_dir=str(CONFIG))
    res = run_scenario(Scenario.from_dict(d, tmp / "flown.yaml", tmp / "bags"), quiet=True)
    assert res.code == 0, res.message
    return open_bag(res.bag_dir)


def _ns(t) -> np.ndarray:
    return np.asarray(t.stamp_ns, dtype=np.int64)


def test_the_sensor_topics_carry_what_the_flight_software_gets(flown):
    n = int(round(SECONDS / DT))
    gyro, frame = flown["/marsis/sensors/gyro"], flown["/marsis/sensors/frame"]
    att = flown["/marsis/attitude"]
    assert len(gyro) == n and len(frame) == n + 1
    assert np.all(gyro["orientation_covariance"][:, 0] == -1.0)          # sensor_msgs/Imu: no orientation
    np.testing.assert_array_equal(_ns(gyro), _ns(att)[1:])                # each sample stamped at its end
    assert frame["gyro_samples"].tolist() == [0] + [1] * n
    # the frame carries the period's samples too (what the flight software reads), the same bits
    from marsis_sim.bag.reader import decoded
    fr = decoded(flown.path, topics=["/marsis/sensors/frame"])["/marsis/sensors/frame"]
    assert [list(f.gyro_stamp_ns) for f in fr] == [[]] + [[int(x)] for x in _ns(gyro)]
    assert np.array_equal(np.array([list(f.gyro_rate_rad_s) for f in fr[1:]]),
                          np.column_stack([gyro["angular_velocity.x"], gyro["angular_velocity.y"],
                                           gyro["angular_velocity.z"]]))
    # star trackers: 2 Hz, each measurement stamped when taken (a multiple of 0.5 s) and in the
    # frame of the first step that ends 0.25 s or more after it (0.3 s later here)
    from marsis_sim.bag.reader import decoded
    frames = decoded(flown.path, topics=["/marsis/sensors/frame"])["/marsis/sensors/frame"]
    ep = _ns(att)[0]
    tags = [(f.step, m.tracker, (m.header.stamp.sec * 10**9 + m.header.stamp.nanosec) - ep, m.valid)
            for f in frames for m in f.star_trackers]
    assert len(tags) == 2 * int(SECONDS * 2 - 1)                          # the last one still on its way
    for step, _name, tag_ns, _valid in tags:
        assert tag_ns % 500_000_000 == 0 and step * 100_000_000 - tag_ns == 300_000_000
    assert {name for _, name, _, _ in tags} == {"str_a", "str_b"}
    # the sun sensors: both heads at 2 Hz, taken at the period's end; a valid one a unit vector
    # inside its 70 deg field, an invalid one says why
    sun = [(f.step, s) for f in frames for s in f.sun_sensors]
    assert len(sun) == 2 * int(SECONDS * 2) and {s.sensor for _, s in sun} == {"css_plus_x", "css_minus_x"}
    for step, s in sun:
        assert (s.header.stamp.sec * 10**9 + s.header.stamp.nanosec) - ep == step * 100_000_000
        v = np.array([s.sun_body.x, s.sun_body.y, s.sun_body.z])
        if s.valid:
            axis = 1.0 if s.sensor == "css_plus_x" else -1.0
            assert abs(np.linalg.norm(v) - 1) < 1e-12 and axis * v[0] > np.cos(np.radians(70.0))
        else:
            assert s.status in (1, 2) and not v.any()


def test_the_flight_software_estimates_then_controls_on_its_estimate(flown):
    from marsis_sim.analysis.metrics import ARCSEC_RAD
    from marsis_sim.analysis.pointing import attitude_error_rad
    est, status, cmd = flown["/marsis/adcs/estimate"], flown["/marsis/adcs/status"], flown["/marsis/wheel_cmd"]
    valid = np.asarray(est["valid"], dtype=bool)
    assert not valid[:8].any() and valid[8:].all()                         # the first solution at step 8
    assert np.all(status["mode"][:8] == 0) and np.all(status["mode"][8:] == 1)    # STANDBY, then NADIR_HOLD
    assert np.all(np.asarray(cmd["motor_torque_nm"])[:8] == 0.0)
    att = flown["/marsis/attitude"]
    q_true = np.column_stack([att[f"q_lvlh_to_body.{c}"] for c in "xyzw"])
    q_est = np.column_stack([est[f"q_lvlh_to_body_est.{c}"] for c in "xyzw"])
    e = attitude_error_rad(q_true[100:], q_est[100:]) / ARCSEC_RAD
    assert 0.5 < np.abs(e).max() < 30.0, np.abs(e).max(axis=0)           # arcseconds: not the truth
    sig = np.sqrt(np.asarray(est["covariance"])[100:, [0, 7, 14]]) / ARCSEC_RAD
    assert np.all(sig < 10.0) and np.all(sig > 0.05)
    # the ECSS knowledge error from the bag: there, and of the same size
    from marsis_sim.analysis.run_metrics import analyze, series_from_bag
    ake = analyze(series_from_bag(flown))["pointing"]["indices"]["AKE_los"]
    assert ake["sample_level_arcsec"] is not None and 0.5 < ake["sample_level_arcsec"] < 30.0


def test_the_nodes_are_their_libraries_to_the_bit(flown):
    """The sensor library fed the bag's truth gives the node's readings; the navigation library
    fed the bag's readings gives the flight software's estimates: the in-process tier's code."""
    from marsis_adcs.config import load_params_file
    from marsis_adcs.navigation import AttitudeDetermination, NavigationParams
    from marsis_sim.bag.reader import decoded
    from marsis_sim.params import merged_parameters
    from marsis_sim.sensors.suite import SensorSuite, sun_direction_mci
    from conftest import adcs_params
    sp = merged_parameters(["timing.yaml", "orbit.yaml", "sensors.yaml"], "sensors", CONFIG)
    suite = SensorSuite(sp, DT, sp["orbit"]["mars_radius_m"], sun_direction_mci(sp))
    m = decoded(flown.path, topics=["/marsis/attitude", "/marsis/orbit", "/marsis/sensors/gyro",
                                    "/marsis/sensors/frame", "/marsis/adcs/estimate"])
    att, orb, gyro, frames, est = (m[t] for t in ("/marsis/attitude", "/marsis/orbit", "/marsis/sensors/gyro",
                                                  "/marsis/sensors/frame", "/marsis/adcs/estimate"))
    ap = adcs_params()
    ap["sensors"] = load_params_file(CONFIG / "sensors.yaml", "sensors")
    nav = AttitudeDetermination(NavigationParams.from_dict(ap))
    v = lambda x: np.array([x.x, x.y, x.z])               # noqa: E731
    q = lambda x: np.array([x.x, x.y, x.z, x.w])          # noqa: E731
    for k in range(1, len(att)):
        r = suite.step(k - 1, k * DT, v(att[k - 1].omega_body_mci_rad_s), v(att[k].omega_body_mci_rad_s),
                       q(att[k].q_mci_to_body), v(orb[k].position_mci_m))
        assert v(gyro[k - 1].angular_velocity).tolist() == (np.asarray(r.gyro[0][1]) / suite.gyro.dt).tolist(), k
        got = [(s.tracker, q(s.q_mci_to_tracker).tolist()) for s in frames[k].star_trackers]
        assert got == [(name, x.q_mci_to_st.tolist()) for name, x in r.trackers], k
    for k in range(len(att)):
        g = [((k * DT), v(gyro[k - 1].angular_velocity))] if k else []
        trk = [(s.tracker, round((s.header.stamp.sec * 10**9 + s.header.stamp.nanosec
                                  - (att[0].header.stamp.sec * 10**9 + att[0].header.stamp.nanosec))) * 1e-9,
                s.valid, q(s.q_mci_to_tracker)) for s in frames[k].star_trackers]
        e = nav.step(g, trk, q(orb[k].q_mci_to_lvlh))
        assert e.valid == est[k].valid, k
        if e.valid:
            assert q(est[k].q_lvlh_to_body_est).tolist() == e.q_lvlh_to_body_est.tolist(), k
            assert list(est[k].covariance) == e.covariance.ravel().tolist(), k


def test_sensors_flown_and_the_sensors_node_go_together(tmp_path):
    from marsis_sim.launch import Scenario
    from marsis_sim.params import ParameterError
    d = yaml.safe_load((ROOT / "ros_ws/scenarios/flown_closed_loop_flex_2pct.yaml").read_text())
    d["params_dir"] = str(CONFIG)
    for change, msg in (({"sensors": "perfect"}, r"'sensors' = 'perfect': allowed ideal, flown"),
                        ({"sensors": "ideal"}, "go together"),):
        with pytest.raises(ParameterError, match=msg):
            Scenario.from_dict({**d, **change}, tmp_path / "s.yaml")
    nodes = {k: v for k, v in d["nodes"].items() if k != "sensors"}
    with pytest.raises(ParameterError, match="go together"):
        Scenario.from_dict({**d, "nodes": nodes}, tmp_path / "s.yaml")


def test_the_in_process_tier_flies_the_same_sensors_to_the_bit(flown, installed_kernel):
    """The same 20 s of the flown doublet in process (marsis_sim.sensors.loop, the flight
    software's marsis_adcs.inprocess.flown_controller): every recorded attitude, wheel momentum
    and on-board estimate is the in-process loop's, bit for bit."""
    from marsis_adcs.config import load_params_files
    from marsis_adcs.inprocess import flown_controller
    from marsis_sim.bag.reader import decoded
    from marsis_sim.params import merged_parameters, node_parameters, plant_parameters
    from marsis_sim.physics.disturbance import TorqueProfile
    from marsis_sim.physics.epoch import epoch_ns
    from marsis_sim.physics.plant_model import PlantModel
    from marsis_sim.sensors.loop import FlownSensing
    from marsis_sim.simulate import simulate
    sp = merged_parameters(["timing.yaml", "orbit.yaml", "sensors.yaml"], "sensors", CONFIG)
    ap = load_params_files([CONFIG / f for f in ("timing.yaml", "spacecraft.yaml", "adcs_inertia_calibrated.yaml",
                                                 "adcs.yaml")])
    ap["sensors"] = {k: sp[k] for k in ("gyros", "star_trackers")}
    ep = epoch_ns(node_parameters(CONFIG / "timing.yaml", "plant").get("epoch_utc"))
    sensing = FlownSensing(sp, DT, sp["orbit"]["mars_radius_m"], ep)
    fsw = flown_controller(ap, DT)
    estimates = []

    def controller(out):
        u = fsw(sensing.inputs(out))
        estimates.append(fsw.estimate)
        return u
    n = int(round(SECONDS / DT))
    prof = TorqueProfile.from_dict(node_parameters(CONFIG / "disturbance.yaml", "disturbance"))
    tr = simulate(PlantModel(plant_parameters("calibrated", CONFIG)), DT, n, controller, prof)
    m = decoded(flown.path, topics=["/marsis/attitude", "/marsis/wheels", "/marsis/adcs/estimate"])
    np.testing.assert_array_equal([[a.roll_rad, a.pitch_rad, a.yaw_rad] for a in m["/marsis/attitude"]], tr.euler_rad)
    np.testing.assert_array_equal([list(w.momentum_nms) for w in m["/marsis/wheels"]], tr.wheel_momentum_nms)
    for k, (rec, e) in enumerate(zip(m["/marsis/adcs/estimate"], estimates)):
        assert rec.valid == e.valid, k
        if e.valid:
            q = rec.q_lvlh_to_body_est
            assert [q.x, q.y, q.z, q.w] == e.q_lvlh_to_body_est.tolist(), k


@pytest.mark.parametrize("override, msg", [
    ({"gyros": {"angle_random_walk_rad_sqrt_s": -1.0}}, "gyros.angle_random_walk_rad_sqrt_s"),
    ({"star_trackers": {"str_a": {"boresight_body": [0.5, 0.5, 0.0]}}}, "must be a unit vector"),
    ({"star_trackers": {"str_a": {"sun_exclusion_deg": 200.0}}}, "sun_exclusion_deg"),
    ({"star_trackers": {"str_b": {"update_rate_hz": 3.0}}}, "whole number of control periods"),
])
def test_a_bad_sensor_figure_is_one_line_exit_2_and_nothing_written(tmp_path, override, msg):
    """Checked before any process starts: the command says which key, exits 2, and writes no bag."""
    import subprocess
    import sys
    d = yaml.safe_load((ROOT / "ros_ws/scenarios/flown_closed_loop_flex_2pct.yaml").read_text())
    d["params_dir"] = str(CONFIG)
    d["nodes"]["sensors"]["overrides"] = override
    f = tmp_path / "bad.yaml"
    f.write_text(yaml.safe_dump(d))
    r = subprocess.run([sys.executable, "-m", "marsis_sim.cli", "launch", str(f), "--out", str(tmp_path / "bags")],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 2, r.stdout + r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and msg in lines[0] and "node 'sensors'" in lines[0], r.stderr
    assert not (tmp_path / "bags").exists()


def test_composed_the_sensors_take_the_plant_state_in_process_and_record_the_same_bag(flown, tmp_path):
    """``layout: composed``: the sensors node, in the simulator's process with the plant, gets
    the plant's attitude and orbit as calls (nodes.container.link_in_process: two deliveries
    less per step on the loop's path) and no longer subscribes to them; every recorded
    message of the loop, the sensors' and the flight software's estimates are those of the
    run with every node in its own process, to the byte."""
    from marsis_sim.bag.reader import raw_messages
    from marsis_sim.launch import Scenario, run_scenario
    d = yaml.safe_load((ROOT / "ros_ws/scenarios/flown_closed_loop_flex_2pct.yaml").read_text())
    d.update(duration_s=SECONDS, params_dir=str(CONFIG), layout="composed")
    res = run_scenario(Scenario.from_dict(d, tmp_path / "flown.yaml", tmp_path / "bags"), quiet=True)
    assert res.code == 0, res.message
    log = (res.bag_dir / "launch" / "sim.log").read_text()
    assert "delivered in process: /marsis/attitude -> sensors, /marsis/orbit -> sensors" in log
    topics = ["/marsis/attitude", "/marsis/wheels", "/marsis/orbit", "/marsis/sensors/gyro", "/marsis/sensors/frame",
              "/marsis/adcs/estimate", "/marsis/wheel_cmd", "/marsis/adcs/status"]

    def payloads(path):
        out: dict = {}
        for topic, _t, data in raw_messages(path, topics=topics):
            out.setdefault(topic, []).append(data)
        return out
    a, b = payloads(flown.path), payloads(res.bag_dir)
    for t in topics:
        assert len(b[t]) >= SECONDS / DT and a[t] == b[t], t
