"""The paper's flexible scenarios run as processes and recorded: the bags against the
independent linear closed loop and against the paper's findings (see the README's table)."""
from __future__ import annotations

import numpy as np
import pytest

from marsis_sim.analysis.audit import doublet, linear_closed_loop_run
from marsis_sim.physics.vehicle.model import load_vehicle
from marsis_sim.analysis.metrics import fit_damped_sine
from marsis_sim.physics.vehicle.modes import vehicle_modes
from marsis_sim.physics.vehicle.statespace import poles, state_space

from conftest import epoch_ns, ROOT

pytestmark = pytest.mark.integration
SCEN = ROOT / "ros_ws" / "scenarios"
SET = "calibrated"          # the set the paper's scenarios run (their bus fitted to the paper's 0.0835 Hz)


def run(name, tmp_path_factory):
    from marsis_sim.bag.reader import decoded
    from marsis_sim.launch import Scenario, run_scenario
    tmp = tmp_path_factory.mktemp(name)
    res = run_scenario(Scenario.load(SCEN / f"{name}.yaml", tmp / "bags"), quiet=True)
    assert res.code == 0, res.message
    msgs = decoded(res.bag_dir, topics=["/marsis/attitude", "/marsis/wheels", "/marsis/booms"])
    att, whl, boom = msgs["/marsis/attitude"], msgs["/marsis/wheels"], msgs["/marsis/booms"]
    t = (np.array([m.header.stamp.sec * 10**9 + m.header.stamp.nanosec for m in att]) - epoch_ns()) * 1e-9
    euler = np.array([[m.roll_rad, m.pitch_rad, m.yaw_rad] for m in att])
    wheel = np.array([m.momentum_nms[2] for m in whl])
    speed = np.array([m.speed_rad_s[2] for m in whl])
    tips = np.array([[[v.x, v.y, v.z] for v in m.tip_deflection_body_m] for m in boom])
    return dict(t=t - t[0], euler=euler, wheel=wheel, speed=speed, tips=tips, boom=boom, bag_dir=res.bag_dir)


@pytest.fixture(scope="module")
def open2(tmp_path_factory):
    return run("paper_open_loop_flex_2pct", tmp_path_factory)


@pytest.fixture(scope="module")
def closed(tmp_path_factory):
    return {z: run(f"paper_closed_loop_flex_{z}pct", tmp_path_factory) for z in (2, 5)}


def test_open_loop_bus_oscillates_at_the_papers_frequency_and_decays_as_damped(open2):
    """Paper: pitch follows a step, roll and yaw essentially unaffected, the bus oscillates at
    0.0835 Hz. The recorded run, read back: within 2 % of it (the shipped scenario runs the
    calibrated set and its summary says so, with its cost in realism). The step is the rigid
    doublet's ``a T^2 / J_zz``; the oscillation is the linear model's pitch-coupled
    eigenfrequency, decaying at its pole's damping."""
    from marsis_sim.analysis.run_metrics import Thresholds, analyze, series_from_bag
    from marsis_sim.bag.dataset import open_bag
    from marsis_sim.bag.summary import summarize
    t, pitch = open2["t"], open2["euler"][:, 1]
    osc = analyze(series_from_bag(open_bag(open2["bag_dir"])), Thresholds(fit_delay_s=3.0))["axes"]["pitch"]["oscillation"]
    assert osc["frequency_hz"] == pytest.approx(0.0835, rel=0.02)
    text = summarize(open2["bag_dir"]).text()
    assert "vehicle         : `calibrated` set: bus pitch inertia" in text and "NOT realisable" in text, text
    assert np.abs(open2["euler"][:, [0, 2]]).max() < 1e-9
    v = load_vehicle(SET, 0.02)
    prof = doublet()
    step = prof.amplitude_nm * prof.pulse_s ** 2 / v.inertia_kgm2[2, 2]
    assert pitch[-1] == pytest.approx(step, rel=0.03)                     # a step, as a rigid body's
    after = t > 25.0
    fit = fit_damped_sine(t[after], pitch[after])
    f_pitch = next(m.frequency_hz for m in vehicle_modes(v, 12) if m.bus_axis == "pitch")
    assert fit.natural_frequency_hz == pytest.approx(f_pitch, rel=0.005)
    cl = poles(state_space(v).sys)
    zeta = next(p.damping for p in cl if abs(p.frequency_hz / f_pitch - 1) < 1e-4)
    assert fit.damping == pytest.approx(zeta, rel=0.05)                   # decays as its damping says
    boom = open2["boom"][-1]
    assert list(boom.boom_names) == ["dipole_minus_x", "dipole_plus_x", "monopole"]
    assert len(boom.modal_coordinates) == len(boom.modal_rates) == 60
    assert 0.03 < np.abs(open2["tips"][:, :, 1]).max() < 0.3               # dipole tips, body y


@pytest.mark.parametrize("z", [2, 5])
def test_recorded_closed_loop_equals_the_linear_closed_loop(closed, z):
    """Recorded pitch and pitch-wheel momentum against the python-control sampled loop of the
    state-space model: within 0.2 % and 1 % of the peaks (as in process)."""
    rec = closed[z]
    lin = linear_closed_loop_run(load_vehicle(SET, z / 100), 0.1, 100.0, doublet())
    assert rec["t"].size == lin.t.size
    peak = np.abs(lin.euler_rad[:, 1]).max()
    assert np.abs(rec["euler"][:, 1] - lin.euler_rad[:, 1]).max() < 0.002 * peak
    assert np.abs(rec["wheel"] - lin.pitch_wheel_nms).max() < 0.01 * np.abs(lin.pitch_wheel_nms).max()


def test_closed_loop_findings_beside_the_paper(closed):
    """Measured on the recorded runs, each against the linear closed loop of the same vehicle;
    the paper's values and why they differ are in `marsis report`. The peak pitch is below the
    paper's 0.2 deg and nearly the same at 2 % and 5 %; the pitch wheel peaks far below the
    paper's 475 rpm (and 1.66 N m s, which disagree with each other)."""
    for z in (2, 5):
        pitch = closed[z]["euler"][:, 1]
        lin = linear_closed_loop_run(load_vehicle(SET, z / 100), 0.1, 100.0, doublet())
        assert np.abs(pitch).max() == pytest.approx(np.abs(lin.euler_rad[:, 1]).max(), rel=0.002)
        assert np.degrees(np.abs(pitch).max()) < 0.2
        assert np.abs(closed[z]["euler"][:, [0, 2]]).max() < 1e-9
    peaks = [np.abs(closed[z]["euler"][:, 1]).max() for z in (2, 5)]
    assert abs(peaks[1] / peaks[0] - 1) < 0.03
    lin2 = linear_closed_loop_run(load_vehicle(SET, 0.02), 0.1, 100.0, doublet())
    rpm = np.abs(closed[2]["speed"]).max() * 60 / (2 * np.pi)
    assert rpm == pytest.approx(np.abs(lin2.pitch_wheel_rad_s).max() * 60 / (2 * np.pi), rel=0.01)
    assert rpm < 475 / 5
    assert np.abs(closed[2]["wheel"]).max() == pytest.approx(np.abs(lin2.pitch_wheel_nms).max(), rel=0.01)
    # more damping: the flexible residual decays faster (tips at the end of the run)
    tip_end = {z: np.abs(closed[z]["tips"][-100:, 1, 1]).max() for z in (2, 5)}
    assert tip_end[5] < 0.8 * tip_end[2]


#: ROS Jazzy's tf2_msgs/msg/TFMessage.msg (github.com/ros2/geometry2, branch jazzy,
#: tf2_msgs/msg/TFMessage.msg) and the type hash ROS computes for it (rosbags' Jazzy store)
JAZZY_TFMESSAGE = "geometry_msgs/TransformStamped[] transforms"
JAZZY_TFMESSAGE_HASH = "RIHS01_e369d0f05a23ae52508854b66f6aa0437f3449d652e8cbf22d5abe85d020f087"


def test_the_scene_and_its_frames_decode_from_the_bag_and_are_the_runs(closed):
    """/marsis/scene and /tf in the paper's closed-loop bag: decoded by rosbags and by mcap_ros2
    from the bag's own schemas; TFMessage's definition and hash are Jazzy's; a frame every 20th
    step (0.5 Hz), each logged at its step's time; its frames are the attitude and the orbit of
    that step, and each boom's line ends at its tip deflection, scaled."""
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory
    from rosbags.rosbag2 import Reader
    from rosbags.typesys import Stores, get_typestore, get_types_from_msg
    from marsis_sim.bag.dataset import open_bag
    from marsis_sim.bag.reader import decoded, mcap_path
    from marsis_sim.params import plant_parameters
    from marsis_sim.visual.scene import SceneModel
    run = closed[2]
    bag = run["bag_dir"]
    info = open_bag(bag).topics
    assert info["/tf"].type == "tf2_msgs/msg/TFMessage" and info["/tf"].type_hash == JAZZY_TFMESSAGE_HASH
    assert info["/marsis/scene"].type == "visualization_msgs/msg/MarkerArray"
    jazzy, store = get_typestore(Stores.ROS2_JAZZY), get_typestore(Stores.EMPTY)
    assert jazzy.hash_rihs01("tf2_msgs/msg/TFMessage") == JAZZY_TFMESSAGE_HASH
    got = {"/tf": [], "/marsis/scene": []}
    with Reader(bag) as r:
        conns = {c.topic: c for c in r.connections}
        assert conns["/tf"].msgdef.data.split("\n", 1)[0].strip() == JAZZY_TFMESSAGE
        for t in got:
            store.register(get_types_from_msg(conns[t].msgdef.data, conns[t].msgtype))
        for name in ("tf2_msgs/msg/TFMessage", "geometry_msgs/msg/TransformStamped", "visualization_msgs/msg/Marker"):
            assert store.fielddefs[name] == jazzy.fielddefs[name], name
        for conn, t_ns, raw in r.messages(connections=[conns[t] for t in got]):
            got[conn.topic].append((t_ns, store.deserialize_cdr(raw, conn.msgtype)))
    with open(mcap_path(bag), "rb") as f:
        via_mcap = {t: [] for t in got}
        for _s, ch, m, msg in make_reader(f, decoder_factories=[DecoderFactory()]).iter_decoded_messages(topics=list(got)):
            via_mcap[ch.topic].append((m.log_time, msg))
    n = len(run["t"])                      # 1001 states
    for topic in got:
        assert len(got[topic]) == len(via_mcap[topic]) >= 0.9 * (n - 1) / 20      # 0.5 Hz: every 20th step
    att = {m.step: m for m in decoded(bag, topics=["/marsis/attitude"])["/marsis/attitude"]}
    orb = {m.step: m for m in decoded(bag, topics=["/marsis/orbit"])["/marsis/orbit"]}
    booms = {m.step: m for m in run["boom"]}
    by_stamp = {a.header.stamp.sec * 10**9 + a.header.stamp.nanosec: k for k, a in att.items()}
    model = SceneModel(plant_parameters(SET))
    undeformed_tip = {b.name: b.undeformed_body_m[-1] for b in model.nodes}
    for (t_ns, tf), (t2, tf2) in zip(got["/tf"], via_mcap["/tf"]):
        assert t_ns == t2
        k = by_stamp[t_ns]                                # logged at its step's stamp
        assert k % 20 == 0
        mci_lvlh, lvlh_body = tf.transforms
        assert (mci_lvlh.header.frame_id, mci_lvlh.child_frame_id, lvlh_body.child_frame_id) == ("mci", "lvlh", "body")
        q = att[k].q_lvlh_to_body
        assert [lvlh_body.transform.rotation.x, lvlh_body.transform.rotation.w] == [q.x, q.w]
        assert [tf2.transforms[1].transform.rotation.y, tf2.transforms[1].transform.rotation.z] == [q.y, q.z]
        p = orb[k].position_mci_m
        np.testing.assert_allclose([mci_lvlh.transform.translation.x, mci_lvlh.transform.translation.y,
                                    mci_lvlh.transform.translation.z], [p.x, p.y, p.z],
                                   rtol=0, atol=1e-12 * np.linalg.norm([p.x, p.y, p.z]))   # (the orbit's round-off)
    for (t_ns, sc), (t2, sc2) in zip(got["/marsis/scene"], via_mcap["/marsis/scene"]):
        k = by_stamp[t_ns]
        lines = [mk for mk in sc.markers if mk.ns == "booms"]
        assert len(lines) == 3 and len(sc2.markers) == len(sc.markers)
        assert all(mk.header.stamp.sec * 10**9 + mk.header.stamp.nanosec == t_ns for mk in sc.markers)
        bm = booms[k]
        for mk, name, tip in zip(lines, bm.boom_names, bm.tip_deflection_body_m):
            end = mk.points[-1]
            np.testing.assert_allclose([end.x, end.y, end.z], undeformed_tip[name] + 10.0 * np.array([tip.x, tip.y, tip.z]),
                                       rtol=0, atol=1e-9)


def test_the_foxglove_layout_reads_the_bags_topics_and_frames(closed):
    """Every plot path of docs/foxglove/marsis_layout.json is a field of the paper's bag with
    numbers in it; the 3D panel's topic is the scene and the frame it follows is one of /tf's."""
    import json
    import re
    from marsis_sim.bag.dataset import open_bag
    from marsis_sim.bag.reader import decoded
    layout = json.loads((ROOT / "docs" / "foxglove" / "marsis_layout.json").read_text())
    bag = open_bag(closed[2]["bag_dir"])
    paths = [p["value"] for k, c in layout["configById"].items() if k.startswith("Plot!") for p in c["paths"]]
    assert len(paths) >= 7
    for path in paths:
        topic, rest = path.split(".", 1)
        idx = [int(i) for i in re.findall(r"\[(\d+)\]", rest)]
        col = bag[topic][re.sub(r"\[\d+\]", "", rest)]
        v = col[:, idx[0]] if idx else col
        assert v.shape == (len(bag[topic]),) and np.isfinite(v).all() and np.abs(v).max() > 0, path
    # each plot's title under the current key (Foxglove reads a panel's title from
    # foxglovePanelTitle; a plot config's own "title" is the deprecated key)
    plots = {k: c for k, c in layout["configById"].items() if k.startswith("Plot!")}
    assert all("title" not in c and c.get("foxglovePanelTitle") for c in plots.values()), plots
    d3 = layout["configById"]["3D!marsis_scene"]
    assert set(d3["topics"]) == {"/marsis/scene"} and "/marsis/scene" in bag.topics
    tf = decoded(bag.path, topics=["/tf"])["/tf"][0]
    assert d3["followTf"] in {x.child_frame_id for x in tf.transforms}
    layout_ids = set(re.findall(r'"((?:3D|Plot)![a-z_]+)"', json.dumps(layout["layout"])))
    assert layout_ids == set(layout["configById"])


def test_animating_a_bag_and_what_cannot_be_animated(closed, tmp_path):
    """marsis animate on the paper's bag writes the frames asked for; a rigid run, a bag without
    its plant parameters and a bag without boom state are one line each, no traceback."""
    import shutil
    import yaml
    from mcap.reader import make_reader
    from mcap.writer import Writer
    from PIL import Image
    from marsis_sim.bag.reader import mcap_path
    from conftest import marsis_cli
    bag = closed[2]["bag_dir"]
    r = marsis_cli("animate", str(bag), "--out", str(tmp_path / "a.gif"), "--speed", "50", "--fps", "5")
    assert r.returncode == 0, r.stderr
    assert Image.open(tmp_path / "a.gif").n_frames == 11              # 100 s at 50 x, 5 frames/s
    # a rigid run: its parameters say so
    rigid = tmp_path / "rigid"
    shutil.copytree(bag, rigid)
    pf = rigid / "launch" / "plant.params.yaml"
    p = yaml.safe_load(pf.read_text())
    p.setdefault("plant", {})["model"] = "rigid"
    pf.write_text(yaml.safe_dump(p))
    # no boom state: the bag's MCAP copied without /marsis/booms, beside the parameters
    nobooms = tmp_path / "nobooms"
    (nobooms / "launch").mkdir(parents=True)
    shutil.copy(bag / "launch" / "plant.params.yaml", nobooms / "launch")
    with open(mcap_path(bag), "rb") as f, open(nobooms / "run.mcap", "wb") as g:
        w = Writer(g)
        w.start(profile="ros2", library="test")
        schemas, chans = {}, {}
        for s, ch, m in make_reader(f).iter_messages():
            if ch.topic == "/marsis/booms":
                continue
            if s.id not in schemas:
                schemas[s.id] = w.register_schema(s.name, s.encoding, s.data)
            if ch.id not in chans:
                chans[ch.id] = w.register_channel(ch.topic, ch.message_encoding, schemas[s.id], ch.metadata)
            w.add_message(chans[ch.id], m.log_time, m.data, m.publish_time, m.sequence)
        w.finish()
    params_gone = tmp_path / "noparams"
    shutil.copytree(bag, params_gone)
    (params_gone / "launch" / "plant.params.yaml").unlink()
    for target, words in ((rigid, "a rigid run"), (nobooms / "run.mcap", "no boom state"),
                          (params_gone, "plant.params.yaml")):
        r = marsis_cli("animate", str(target), "--out", str(tmp_path / "x.gif"))
        lines = r.stderr.strip().splitlines()
        assert r.returncode != 0 and len(lines) == 1 and words in lines[0] and "Traceback" not in r.stderr, r.stderr
