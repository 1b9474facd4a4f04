"""The whole loop as separate processes: launch real nodes, assert on the recorded bag."""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from conftest import CONFIG, ROOT, epoch_ns, plant_params

pytestmark = pytest.mark.integration

DATA_TOPICS = ["/clock", "/marsis/attitude", "/marsis/wheels", "/marsis/orbit", "/marsis/booms",
               "/marsis/disturbance", "/marsis/wheel_cmd", "/marsis/adcs/status"]
DT, DURATION = 0.01, 2.0
N = int(DURATION / DT)


def scenario(tmp_path: Path, name: str, adcs=True, controller=None, overrides=None,
             input_timeout_s=20.0, **top) -> Path:
    nodes = {"recorder": {"params": ["recorder.yaml"]},
             "plant": {"params": ["timing.yaml", "spacecraft.yaml", "orbit.yaml", "plant.yaml",
                                  "booms_calibrated.yaml", "vehicle.yaml"],
                       "overrides": {"loop": {"input_timeout_s": input_timeout_s, "start_timeout_s": 60.0}}},
             "disturbance": {"params": ["timing.yaml", "disturbance.yaml"],
                             "overrides": {"profile": {"start_s": 0.5, "pulse_s": 0.5}}}}
    if adcs:
        nodes["adcs"] = {"params": ["timing.yaml", "spacecraft.yaml", "adcs_inertia_predictive.yaml", "adcs.yaml"]}
    if controller:
        nodes["controller"] = {"command": [sys.executable, str(ROOT / "tests/helpers/quitting_controller.py"),
                                           *controller]}
    for n, o in (overrides or {}).items():
        nodes[n].setdefault("overrides", {}).update(o)
    d = {"name": name, "duration_s": DURATION, "step_s": DT, "mode": "lockstep",
         "params_dir": str(CONFIG), "nodes": nodes, "wall_timeout_s": 120.0}
    d.update(top)
    f = tmp_path / f"{name}.yaml"
    f.write_text(yaml.safe_dump(d))
    return f


def launch(path, tmp_path):
    from marsis_sim.launch import Scenario, run_scenario
    return run_scenario(Scenario.load(path, tmp_path / "bags"), quiet=True)


@pytest.fixture(scope="module")
def closed_loop_runs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("closed")
    f = scenario(tmp, "closed")
    return [launch(f, tmp) for _ in range(2)]


def test_bag_layout_and_rosbag2_metadata(closed_loop_runs):
    from marsis_sim.bag.reader import channels, metadata
    res = closed_loop_runs[0]
    assert res.code == 0, res.message
    assert (res.bag_dir / "metadata.yaml").is_file()
    assert (res.bag_dir / f"{res.bag_dir.name}_0.mcap").is_file()
    meta = metadata(res.bag_dir)
    assert meta["version"] == 9 and meta["storage_identifier"] == "mcap" and meta["ros_distro"] == "jazzy"
    counts = {t["topic_metadata"]["name"]: t["message_count"] for t in meta["topics_with_message_count"]}
    assert set(DATA_TOPICS) <= set(counts)
    for t in DATA_TOPICS:                     # one message per published state, steps 0..N
        assert counts[t] == N + 1, t
    assert meta["message_count"] == sum(counts.values())
    ch = channels(res.bag_dir)
    att = ch["/marsis/attitude"]
    assert att["profile"] == "ros2" and att["schema_encoding"] == "ros2msg"
    assert att["message_encoding"] == "cdr" and att["schema_name"] == "marsis_msgs/msg/AttitudeState"
    text = att["schema_text"]
    assert text.startswith("# Attitude of the spacecraft bus")
    for dep in ("MSG: std_msgs/Header", "MSG: builtin_interfaces/Time", "MSG: geometry_msgs/Quaternion",
                "MSG: geometry_msgs/Vector3"):
        assert text.count("\n" + "=" * 80 + "\n" + dep + "\n") == 1, dep
    qos = yaml.safe_load(att["metadata"]["offered_qos_profiles"])
    # offered transient-local (a reader matched after step 0 went out still gets it)
    assert qos[0]["reliability"] == "reliable" and qos[0]["durability"] == "transient_local"
    # copied from the discovered offers: /rosout offers a 10 s lifespan (issue #7, point 9)
    rosout = yaml.safe_load(ch["/rosout"]["metadata"]["offered_qos_profiles"])
    assert rosout and all(q["lifespan"] == {"sec": 10, "nsec": 0} for q in rosout), rosout
    assert qos[0]["lifespan"] == {"sec": 9223372036, "nsec": 854775807}
    assert att["metadata"]["topic_type_hash"].startswith("RIHS01_")
    tmeta = {t["topic_metadata"]["name"]: t["topic_metadata"] for t in meta["topics_with_message_count"]}
    assert tmeta["/marsis/attitude"]["type_description_hash"] == att["metadata"]["topic_type_hash"]


def test_decoded_values_and_step_indices(closed_loop_runs):
    from marsis_sim.bag.reader import decoded
    msgs = decoded(closed_loop_runs[0].bag_dir, topics=DATA_TOPICS)
    att = msgs["/marsis/attitude"]
    assert [m.step for m in att] == list(range(N + 1))
    # ROS time = the mission epoch + simulation time, in whole nanoseconds (issue #7, point 9)
    ep = epoch_ns()
    assert ep == 1119225600 * 10**9                                        # 2005-06-20T00:00:00Z
    t_ns = np.array([m.header.stamp.sec * 10**9 + m.header.stamp.nanosec for m in att]) - ep
    np.testing.assert_array_equal(t_ns, np.arange(N + 1) * int(round(DT * 1e9)))
    for topic in ("/marsis/wheel_cmd", "/marsis/disturbance", "/marsis/adcs/status"):
        assert sorted(m.step for m in msgs[topic]) == list(range(N + 1)), topic
    dist = {m.step: m.torque_body_nm.z for m in msgs["/marsis/disturbance"]}
    assert all(dist[k] == 0.0 for k in range(50))
    assert all(dist[k] == 0.33 for k in range(50, 100))
    assert all(dist[k] == -0.33 for k in range(100, 150))
    assert all(dist[k] == 0.0 for k in range(150, N + 1))
    status = msgs["/marsis/adcs/status"]
    assert all(s.mode == 1 for s in status)                       # MODE_NADIR_HOLD
    pitch = np.array([m.pitch_rad for m in att])
    assert 1e-5 < np.abs(pitch).max() < np.deg2rad(0.2)           # disturbed, and held
    clock = np.array([m.clock.sec * 10**9 + m.clock.nanosec for m in msgs["/clock"]]) - ep
    np.testing.assert_array_equal(clock, np.arange(N + 1) * int(round(DT * 1e9)))


def test_bag_replays_exactly_through_an_independent_plant(closed_loop_runs, installed_kernel):
    """Feed the recorded commands and disturbances to a fresh in-process truth model (with
    the node's compiled step): every recorded state must be reproduced bit for bit (decoded
    values are the published ones)."""
    from marsis_sim.bag.reader import decoded
    from marsis_sim.physics.plant_model import PlantModel
    msgs = decoded(closed_loop_runs[0].bag_dir, topics=DATA_TOPICS)
    cmd = {m.step: np.array(m.motor_torque_nm) for m in msgs["/marsis/wheel_cmd"]}
    dist = {m.step: np.array([m.torque_body_nm.x, m.torque_body_nm.y, m.torque_body_nm.z])
            for m in msgs["/marsis/disturbance"]}
    model = PlantModel(plant_params())
    for k, m in enumerate(msgs["/marsis/attitude"]):
        out = model.outputs()
        q = m.q_lvlh_to_body
        assert [q.x, q.y, q.z, q.w] == out.q_lvlh_to_body.tolist(), k
        w = m.omega_body_mci_rad_s
        assert [w.x, w.y, w.z] == out.omega_body_mci_rad_s.tolist(), k
        assert m.pitch_rad == out.euler_rad[1]
        if k < N:
            model.step(DT, cmd[k], dist[k])
    whl = msgs["/marsis/wheels"][-1]
    assert list(whl.momentum_nms) == model.outputs().wheel_momentum_nms.tolist()


def test_two_runs_give_byte_identical_payloads(closed_loop_runs):
    from marsis_sim.bag.reader import raw_messages
    a, b = ({}, {})
    for res, store in zip(closed_loop_runs, (a, b)):
        assert res.code == 0, res.message
        for topic, _t, data in raw_messages(res.bag_dir, topics=DATA_TOPICS):
            store.setdefault(topic, []).append(data)
    for topic in DATA_TOPICS:       # in recorded order: each topic's messages come in step order
        assert len(a[topic]) == N + 1 and a[topic] == b[topic], topic


def test_open_loop_runs_without_adcs(tmp_path):
    from marsis_sim.bag.reader import decoded, metadata
    res = launch(scenario(tmp_path, "open", adcs=False,
                          overrides={"plant": {"plant": {"model": "rigid"}}}), tmp_path)
    assert res.code == 0, res.message
    topics = {t["topic_metadata"]["name"] for t in metadata(res.bag_dir)["topics_with_message_count"]}
    assert "/marsis/wheel_cmd" not in topics
    att = decoded(res.bag_dir, topics=["/marsis/attitude"])["/marsis/attitude"]
    assert len(att) == N + 1
    # open loop: the doublet's net pitch impulse is zero but the pitch angle keeps a step
    pitch = np.array([m.pitch_rad for m in att])
    J = 1230.86
    # rigid bus: after the doublet the rate returns to LVLH rate and pitch holds 0.33 T^2 / J
    assert pitch[-1] == pytest.approx(0.33 * 0.5**2 / J, rel=0.005)
    assert np.abs(pitch[150:] - pitch[-1]).max() < 1e-3 * pitch[-1]   # a step, held


def test_missing_command_times_out_naming_the_topic(tmp_path):
    from marsis_sim.bag.reader import decoded
    res = launch(scenario(tmp_path, "hang", adcs=False, controller=["--after", "50", "--then", "hang"],
                          input_timeout_s=2.0), tmp_path)
    assert res.code != 0
    log = (res.bag_dir / "launch" / "plant.log").read_text()
    assert "no message on /marsis/wheel_cmd for step 50" in log
    att = decoded(res.bag_dir, topics=["/marsis/attitude"])["/marsis/attitude"]
    assert [m.step for m in att] == list(range(51))      # nothing recorded so far is lost


def test_dead_node_stops_the_run_and_keeps_the_bag(tmp_path):
    from marsis_sim.bag.reader import decoded
    res = launch(scenario(tmp_path, "dies", adcs=False, controller=["--after", "30", "--then", "exit"]), tmp_path)
    assert res.code != 0
    assert "node 'controller' exited with status 7 before the end of the run" in res.message
    att = decoded(res.bag_dir, topics=["/marsis/attitude"])["/marsis/attitude"]
    assert [m.step for m in att] == list(range(31))


def test_a_command_for_the_wrong_step_is_never_applied(tmp_path):
    """A controller that labels its answers with the next step: the plant never applies a
    command to a step it does not name, records the first wrong label as an event, and times
    out saying that a command came for another step (which one)."""
    from marsis_sim.bag.dataset import open_bag
    res = launch(scenario(tmp_path, "wrong", adcs=False, controller=["--after", "30", "--then", "wrong_step"],
                          input_timeout_s=2.0), tmp_path)
    assert res.code != 0
    log = (res.bag_dir / "launch" / "plant.log").read_text()
    assert ("no message on /marsis/wheel_cmd for step 30 (/marsis/wheel_cmd came for step 31 instead: "
            "a wrong step label)") in log
    assert "came for step 31 instead" in res.message
    ev = open_bag(res.bag_dir)["/marsis/events"]
    assert list(ev["code"]) == ["wrong_step"] and list(ev.step) == [30]
    assert "a message for step 31 came while the plant waits for step 30" in ev["text"][0]


def test_recorded_sequences_and_log_times(closed_loop_runs):
    """Each channel's MCAP sequence numbers count its messages from 0, in file order. Every
    message's log time is its step's simulation time: the header stamp of every stamped
    message, the value of every /clock tick (was: up to 1.7 s ahead on 156 of 1001 messages,
    and /clock at 0, 0.4, 1.2, 1.2 s for 0, 0.1, 0.2, 0.3), so that two runs' bags agree in
    their log times too, and the bag starts at the mission epoch."""
    from mcap.reader import make_reader
    from marsis_sim.bag.dataset import open_bag
    from marsis_sim.bag.reader import mcap_path
    seq = {}
    with open(mcap_path(closed_loop_runs[0].bag_dir), "rb") as f:
        for _s, ch, msg in make_reader(f).iter_messages(log_time_order=False):
            seq.setdefault(ch.topic, []).append(msg.sequence)
    for topic in DATA_TOPICS:
        assert seq[topic] == list(range(len(seq[topic]))), topic
    bags = [open_bag(r.bag_dir) for r in closed_loop_runs]
    for bag in bags:
        assert bag.start_ns == epoch_ns()
        for topic in DATA_TOPICS + ["/marsis/recorder/status"]:
            td = bag[topic]
            if topic == "/clock":
                value = td["clock.sec"].astype(np.int64) * 1_000_000_000 + td["clock.nanosec"]
                np.testing.assert_array_equal(td.log_time_ns, value)
                np.testing.assert_array_equal(td.t, np.arange(N + 1) * int(DT * 1e9) / 1e9)
            else:
                np.testing.assert_array_equal(td.log_time_ns, td.stamp_ns, err_msg=topic)
    for topic in DATA_TOPICS:
        np.testing.assert_array_equal(bags[0][topic].log_time_ns, bags[1][topic].log_time_ns, err_msg=topic)


def test_the_bag_records_the_plan_and_that_the_run_completed(closed_loop_runs):
    from marsis_sim.bag.dataset import open_bag
    from marsis_sim.bag.reader import metadata
    run = open_bag(closed_loop_runs[0].bag_dir).run
    assert run["planned_duration_s"] == DURATION and run["planned_steps"] == N and run["step_s"] == DT
    assert run["end"] == "completed" and run["recorded_steps"] == N
    assert run["disturbance"] == {"start_s": 0.5, "end_s": 1.5} and run["scenario"] == "closed"
    import json
    assert json.loads(metadata(closed_loop_runs[0].bag_dir)["custom_data"]["marsis_run"]) == run


def test_flow_control_window_counts_only_the_progress_topic(tmp_path):
    """A 5-step window (the 200-step default is never reached by a 200-step run): the run
    completes with every step recorded, and the recorder's progress, as the plant sees it on
    the recorded status topic, counts attitude messages only: never more than were logged."""
    from marsis_sim.bag.reader import decoded
    res = launch(scenario(tmp_path, "window", overrides={
        "plant": {"loop": {"input_timeout_s": 20.0, "start_timeout_s": 60.0, "recorder_window_steps": 5}},
        "recorder": {"status_every_n": 1}}), tmp_path)
    assert res.code == 0, res.message
    msgs = decoded(res.bag_dir, topics=["/marsis/attitude", "/marsis/recorder/status"])
    assert [m.step for m in msgs["/marsis/attitude"]] == list(range(N + 1))
    progress = [m.progress_count for m in msgs["/marsis/recorder/status"]]
    assert max(progress) <= N + 1
    assert max(progress) >= N - 5         # it did count, up to the end


def test_recorded_run_equals_the_in_process_simulation_with_an_external_torque(tmp_path, installed_kernel):
    """A 3 Hz sinusoidal torque on the bus (ROUTE_EXTERNAL) about an oblique axis, the flight
    software closing the loop: the recorded disturbance, attitude and wheel momenta are
    exactly (bit for bit) those of the in-process loop of the same parameters and the same
    compiled step, which samples the profile at mid-step as the disturbance node does."""
    from marsis_sim.bag.reader import decoded
    from marsis_sim.physics.disturbance import TorqueProfile
    from marsis_sim.physics.plant_model import PlantModel
    from marsis_sim.simulate import simulate
    sys.path.insert(0, str(ROOT / "tests" / "helpers"))
    from inprocess import adcs_controller
    prof = {"kind": "sine", "route": "external", "axis_body": [0.6, 0.0, 0.8], "amplitude_nm": 0.2,
            "start_s": 0.25, "frequency_hz": 3.0, "cycles": 4.0}
    res = launch(scenario(tmp_path, "ext", overrides={"disturbance": {"profile": prof}}), tmp_path)
    assert res.code == 0, res.message
    msgs = decoded(res.bag_dir, topics=["/marsis/attitude", "/marsis/disturbance", "/marsis/wheels"])
    dist = msgs["/marsis/disturbance"]
    assert {m.route for m in dist} == {1}                                  # ROUTE_EXTERNAL
    tr = simulate(PlantModel(plant_params()), DT, N, adcs_controller(CONFIG, DT),
                  TorqueProfile.from_dict({"profile": prof}))
    rec = np.array([[m.torque_body_nm.x, m.torque_body_nm.y, m.torque_body_nm.z] for m in dist])
    assert np.abs(rec[:, 2]).max() > 0.159                            # 0.8 x 0.2 N m
    np.testing.assert_array_equal(rec[:N], tr.disturbance_nm)
    np.testing.assert_array_equal([[m.roll_rad, m.pitch_rad, m.yaw_rad] for m in msgs["/marsis/attitude"]],
                                  tr.euler_rad)
    np.testing.assert_array_equal([list(m.momentum_nms) for m in msgs["/marsis/wheels"]], tr.wheel_momentum_nms)
    # issue #8: the recorded run analysed gives exactly the in-process run's metrics
    from marsis_sim.analysis.run_metrics import analyze, series_from_bag, series_from_trajectory
    from marsis_sim.bag.dataset import open_bag
    bag = open_bag(res.bag_dir)
    names = tuple(bag["/marsis/wheels"]["wheel_names"][0])
    booms = tuple(bag["/marsis/booms"]["boom_names"][0])
    from marsis_sim.bag import run_record
    recorded = analyze(series_from_bag(bag))
    plan = run_record.plan("ext", DURATION, DT, "lockstep", None, TorqueProfile.from_dict({"profile": prof}).span_s(),
                           "/marsis/attitude")
    in_process = analyze(series_from_trajectory(tr, names, booms, run_record.completed(plan)))
    assert recorded["run"] == {"planned_duration_s": DURATION, "end": "completed", "end_detail": ""}
    assert recorded["axes"]["pitch"]["peak_error_arcsec"] > 1.0 and len(recorded["booms"]) == 3
    assert repr(recorded) == repr(in_process)


def test_nan_command_is_rejected_with_a_clear_error(tmp_path):
    res = launch(scenario(tmp_path, "nan", adcs=False, controller=["--after", "20", "--then", "nan"]), tmp_path)
    assert res.code != 0 and "plant" in res.message
    log = (res.bag_dir / "launch" / "plant.log").read_text()
    assert "/marsis/wheel_cmd step 20: motor_torque_nm is not finite: [0.0, nan, 0.0]" in log


def test_bag_opens_in_an_independent_rosbag2_reader(closed_loop_runs):
    """rosbags (a separate implementation of rosbag2 and its MCAP storage) reads the bag,
    its metadata and QoS, and decodes the CDR with types parsed from the stored schema."""
    from rosbags.rosbag2 import Reader
    from rosbags.typesys import Stores, get_typestore, get_types_from_msg
    from marsis_sim.bag.reader import decoded
    bag = closed_loop_runs[0].bag_dir
    ours = decoded(bag, topics=["/marsis/attitude", "/marsis/wheels"])
    store = get_typestore(Stores.EMPTY)
    with Reader(bag) as reader:
        conns = {c.topic: c for c in reader.connections}
        assert conns["/marsis/attitude"].msgcount == N + 1
        assert conns["/marsis/attitude"].ext.offered_qos_profiles[0].reliability.name == "RELIABLE"
        for topic in ("/marsis/attitude", "/marsis/wheels"):
            store.register(get_types_from_msg(conns[topic].msgdef.data, conns[topic].msgtype))
        got = {"/marsis/attitude": [], "/marsis/wheels": []}
        for conn, _t, raw in reader.messages(connections=[conns[t] for t in got]):
            got[conn.topic].append(store.deserialize_cdr(raw, conn.msgtype))
    for a, b in zip(got["/marsis/attitude"], ours["/marsis/attitude"]):
        assert (a.step, a.pitch_rad, a.q_lvlh_to_body.w) == (b.step, b.pitch_rad, b.q_lvlh_to_body.w)
    for a, b in zip(got["/marsis/wheels"], ours["/marsis/wheels"]):
        assert list(a.momentum_nms) == list(b.momentum_nms) and list(a.wheel_names) == list(b.wheel_names)


def test_plant_alone_with_standard_ros_args_and_a_user_controller(tmp_path):
    """A user runs the installed plant executable by hand with --ros-args --params-file and
    their own controller process; no launcher, no recorder."""
    import os
    import subprocess
    from marsis_sim.launch import acquire_domain_id
    dom, lock = acquire_domain_id()
    env = dict(os.environ, ROS_DOMAIN_ID=str(dom))
    plant_exe = ROOT / "ros_ws/install/marsis_sim/lib/marsis_sim/plant"
    args = [str(plant_exe), "--ros-args"]
    for f in ("timing", "spacecraft", "orbit", "plant", "booms_calibrated", "vehicle"):
        args += ["--params-file", str(CONFIG / f"{f}.yaml")]
    # a user's own overrides: node-specific entries win over the shared files loaded before
    mine = tmp_path / "my_plant.yaml"
    mine.write_text(yaml.safe_dump({"plant": {"ros__parameters": {
        "duration_s": 0.5, "loop": {"required_inputs": ["command"]}}}}))
    args += ["--params-file", str(mine)]
    ctrl = subprocess.Popen([sys.executable, str(ROOT / "tests/helpers/quitting_controller.py"),
                             "--after", "1000"], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        res = subprocess.run(args, env=env, capture_output=True, text=True, timeout=60)
    finally:
        ctrl.terminate()
        try:
            rc = ctrl.wait(timeout=10)
        except subprocess.TimeoutExpired:       # never leave it behind; the assert says why
            ctrl.kill()
            ctrl.wait()
            rc = None
        lock.close()
    assert rc == 0, "the controller did not stop on SIGTERM"
    assert res.returncode == 0, res.stdout + res.stderr
    assert "run complete: 50 steps" in res.stdout + res.stderr


def test_realtime_mode_paces_to_the_wall_clock(tmp_path):
    from marsis_sim.bag.reader import decoded
    res = launch(scenario(tmp_path, "rt", mode="realtime"), tmp_path)
    assert res.code == 0, res.message
    from marsis_sim.bag.summary import loop_stats
    st = loop_stats(res.bag_dir)
    steps, sim, wall, late, missing = st.steps, st.simulated_s, st.wall_s, st.late, st.missing
    # paced to the wall clock: never faster than real time (lock-step runs this in ~0.4 s)
    assert steps == N and sim - 2 * DT <= wall < 2.0 * sim
    assert late + missing < N                                     # counted, and mostly on time
    att = decoded(res.bag_dir, topics=["/marsis/attitude"])["/marsis/attitude"]
    assert [a.step for a in att] == list(range(N + 1))
    # issue #8: the recorded wall-clock spacing paces the steps, and the command latency is in the bag
    from marsis_sim.analysis.run_metrics import analyze, series_from_bag
    from marsis_sim.bag.dataset import open_bag
    bag = open_bag(res.bag_dir)
    pub = bag["/marsis/attitude"].publish_time_ns * 1e-9
    assert (pub[-1] - pub[0]) == pytest.approx(N * DT, abs=0.25)        # wall clock, not sim time
    rt = analyze(series_from_bag(bag))["realtime"]
    lat = rt["command_latency_s"]
    # measured and ordered; how small it is depends on the machine's load: make bench says
    assert 0.0 < lat["median"] <= lat["p99"] <= lat["max"] < N * DT, rt
    assert rt["missing_commands"] == missing


def test_recorder_picks_up_a_topic_that_appears_mid_run(tmp_path):
    from marsis_sim.bag.reader import decoded
    res = launch(scenario(tmp_path, "late", adcs=False, duration_s=6.0,
                          controller=["--after", "50", "--then", "continue", "--late-topic"]), tmp_path)
    assert res.code == 0, res.message
    late = decoded(res.bag_dir, topics=["/late_topic"]).get("/late_topic", [])
    # appeared at step 50 of 600: picked up within the discovery period, kept to the end
    assert len(late) > 300 and late[-1].data == 600


def test_killed_recorder_loses_only_its_last_chunk(tmp_path):
    """SIGKILL the recorder mid-run: the launcher stops the run, names the recorder, and
    recovers every complete record into a valid bag."""
    import os
    import signal
    import threading
    import time
    from marsis_sim.bag.reader import decoded, metadata
    from marsis_sim.launch import Scenario, run_scenario
    f = scenario(tmp_path, "killrec", duration_s=60.0)
    bag_root = tmp_path / "bags"

    def killer():
        t_end = time.monotonic() + 60
        log = bag_root / "killrec" / "launch" / "plant.log"
        while time.monotonic() < t_end:
            if log.exists() and "start gate open" in log.read_text():
                break
            time.sleep(0.05)
        time.sleep(3.0)
        for pid in os.listdir("/proc"):
            try:
                cmd = open(f"/proc/{pid}/cmdline").read()
            except OSError:
                continue
            if "recorder_node" in cmd and str(bag_root) in cmd:
                os.kill(int(pid), signal.SIGKILL)

    th = threading.Thread(target=killer)
    th.start()
    res = run_scenario(Scenario.load(f, bag_root), quiet=True)
    th.join()
    assert res.code != 0 and "node 'recorder' was killed by SIGKILL" in res.message
    meta = metadata(res.bag_dir)
    assert (res.bag_dir / "killrec_0.mcap.damaged").is_file()
    att = decoded(res.bag_dir, topics=["/marsis/attitude"])["/marsis/attitude"]
    assert len(att) > 100 and [a.step for a in att] == list(range(len(att)))
    assert meta["message_count"] > 500


def test_four_skewed_wheels_in_the_closed_loop(tmp_path):
    """Any N >= 3: a four-wheel pyramid configured once in the shared spacecraft parameters
    drives both the plant and the ADCS allocation."""
    from marsis_sim.bag.reader import decoded
    c = float(np.cos(np.deg2rad(54.7356)))
    s = float(np.sin(np.deg2rad(54.7356)) / np.sqrt(2))
    wheels = {"wheels": {"names": ["a", "b", "c", "d"],
                         "axes_body": [s, s, c, -s, s, c, -s, -s, c, s, -s, c]}}
    res = launch(scenario(tmp_path, "four", overrides={
        "plant": {**wheels, "plant": {"initial": {"wheel_speed_rad_s": [0.0, 0.0, 0.0, 0.0]}}},
        "adcs": wheels}), tmp_path)
    assert res.code == 0, res.message
    msgs = decoded(res.bag_dir, topics=["/marsis/wheels", "/marsis/adcs/status", "/marsis/attitude"])
    assert all(len(w.momentum_nms) == 4 for w in msgs["/marsis/wheels"])
    assert all(st.mode == 1 and len(st.motor_torque_nm) == 4 for st in msgs["/marsis/adcs/status"])
    # the request is delivered exactly (no limit reached) and the attitude is held
    st = msgs["/marsis/adcs/status"][120]
    req, got = st.torque_request_body_nm, st.torque_allocated_body_nm
    np.testing.assert_allclose([got.x, got.y, got.z], [req.x, req.y, req.z], atol=1e-12)
    assert max(abs(a.pitch_rad) for a in msgs["/marsis/attitude"]) < np.deg2rad(0.2)


def test_marsis_command_works_without_sourcing_anything(closed_loop_runs):
    import os
    import subprocess
    env = {k: v for k, v in os.environ.items()
           if k not in ("PYTHONPATH", "AMENT_PREFIX_PATH", "LD_LIBRARY_PATH", "CMAKE_PREFIX_PATH",
                        "_ROS_WHEELS_BOOTSTRAP_COMPLETE", "MARSIS_ROOT")}
    env["PATH"] = "/usr/bin:/bin"
    res = subprocess.run([str(ROOT / ".venv/bin/marsis"), "summary", str(closed_loop_runs[0].bag_dir)],
                         env=env, capture_output=True, text=True, timeout=60)
    assert res.returncode == 0, res.stderr
    assert "MARSIS run summary" in res.stdout and f"{N} steps" in res.stdout


def test_mission_epoch_of_a_scenario_sets_ros_time_and_bags_show_its_date(tmp_path):
    """`epoch_utc` in a scenario: every stamp and log time is that epoch + simulation time, the
    disturbance still acts at the same simulation times, and `marsis info` shows the date."""
    from conftest import marsis_cli
    from marsis_sim.bag.dataset import open_bag
    res = launch(scenario(tmp_path, "epoch", epoch_utc="2010-01-01T00:00:00Z"), tmp_path)
    assert res.code == 0, res.message
    bag = open_bag(res.bag_dir)
    att, dist = bag["/marsis/attitude"], bag["/marsis/disturbance"]
    assert int(att.stamp_ns[0]) == 1262304000 * 10**9 and bag.start_ns == 1262304000 * 10**9
    on = dist.t[np.abs(dist["torque_body_nm.z"]) > 0]
    assert on[0] == pytest.approx(0.5) and on[-1] == pytest.approx(1.49)     # the profile's 0.5 s + 2 x 0.5 s
    r = marsis_cli("info", str(res.bag_dir))
    assert "Start:             Jan 01 2010 00:00:00.000" in r.stdout, r.stdout
    bad = scenario(tmp_path, "bad_epoch", epoch_utc="2010-13-01")
    r = marsis_cli("check", str(bad))
    assert r.returncode == 2 and "epoch_utc" in r.stderr and r.stderr.count("\n") == 1, r.stderr


def test_nodes_leave_no_shared_memory_and_complete_logs(tmp_path):
    """The nodes end by ``os._exit`` once rclpy is shut down (``nodes.common.exit_now``, and the
    ADCS's own main), skipping the interpreter's finalisation. Fast DDS must have released
    its shared-memory segments before that (a process that skips it leaves
    ``/dev/shm/fastrtps_*`` files behind, measured), and every node's log must be complete."""
    shm = Path("/dev/shm")
    before = set(p.name for p in shm.iterdir()) if shm.is_dir() else set()
    res = launch(scenario(tmp_path, "exits"), tmp_path)
    assert res.code == 0, res.message
    if shm.is_dir():
        left = sorted(p.name for p in shm.iterdir() if "fastrtps" in p.name and p.name not in before)
        assert left == []
    logs = {n: (res.bag_dir / "launch" / f"{n}.log").read_text() for n in ("plant", "recorder", "adcs")}
    assert f"run complete: {N} steps" in logs["plant"]
    assert "bag closed:" in logs["recorder"].splitlines()[-1]
    assert "adcs ready" in logs["adcs"] and "Traceback" not in "".join(logs.values())


def test_the_run_ends_only_once_the_recorder_has_every_step_of_each_per_step_topic(tmp_path, closed_loop_runs):
    """At the end the plant waits until the recorder has all N + 1 messages of its states,
    its inputs and the scenario's other per-step topics (``loop.recorded_step_topics``),
    while every node is still there to resend; only then are the nodes stopped. Named as a
    per-step topic, ``/rosout`` (a few lines a run) is never complete: the run ends with the
    timeout, naming it and what the bag has of it."""
    import re
    loop = {"input_timeout_s": 2.0, "start_timeout_s": 60.0, "recorded_step_topics": ["/rosout"]}
    res = launch(scenario(tmp_path, "behind", overrides={"plant": {"loop": loop}}), tmp_path)
    assert res.code == 1
    m = re.search(r"did not confirm every step within 2.0 s: it has /rosout \((\d+) of 201\)", res.message)
    assert m and 0 < int(m[1]) < 201, res.message
    from marsis_sim.bag.reader import metadata
    counts = {t["topic_metadata"]["name"]: t["message_count"] for t in metadata(res.bag_dir)["topics_with_message_count"]}
    for t in DATA_TOPICS:                      # and all the rest was complete
        assert counts[t] == N + 1, t
    # the launcher names the ADCS status as a per-step topic of a closed-loop run
    plant_run = yaml.safe_load((closed_loop_runs[0].bag_dir / "launch" / "plant.run.yaml").read_text())
    assert plant_run["plant"]["ros__parameters"]["loop"]["recorded_step_topics"] == ["/marsis/adcs/status"]


def test_bad_per_step_topics_are_refused_naming_the_field():
    from marsis_sim.loop_params import LoopParams
    from marsis_sim.params import ParameterError
    p = {"step_s": 0.1, "duration_s": 1.0, "loop": {"recorded_step_topics": ["marsis/adcs/status"]}}
    with pytest.raises(ParameterError, match=r"'loop.recorded_step_topics' has 'marsis/adcs/status'"):
        LoopParams.from_dict(p)
    p["loop"]["recorded_step_topics"] = ["", "/marsis/adcs/status"]
    assert LoopParams.from_dict(p).step_topics == ("/marsis/adcs/status",)


def test_a_topic_the_recorder_excludes_is_not_waited_for(tmp_path):
    """``exclude_regex`` leaves a topic out of the bag; the recorder says so in its status,
    and the plant's start gate (every topic of the graph subscribed by the recorder) does
    not wait for it. It waited for ever before."""
    ov = {"recorder": {"exclude_regex": "^/marsis/booms$"},
          "plant": {"loop": {"start_timeout_s": 20.0, "input_timeout_s": 10.0}}}
    res = launch(scenario(tmp_path, "excl", overrides=ov), tmp_path)
    assert res.code == 0, res.message
    from marsis_sim.bag.reader import metadata
    counts = {t["topic_metadata"]["name"]: t["message_count"] for t in metadata(res.bag_dir)["topics_with_message_count"]}
    assert "/marsis/booms" not in counts and counts["/marsis/attitude"] == N + 1
