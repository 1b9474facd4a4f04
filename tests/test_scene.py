"""The scene's geometry, its messages' bytes, and animations (no ROS run: tests/test_paper_runs.py
holds a recorded scene against the run's own states)."""
from __future__ import annotations

import os
import stat
import sys

import numpy as np
import pytest
from builtin_interfaces.msg import Time
from rclpy.serialization import deserialize_message, serialize_message
from visualization_msgs.msg import MarkerArray

from marsis_sim.bag.stamps import cdr_stamp_ns, stamp_offset
from marsis_sim.params import ParameterError
from marsis_sim.visual.scene import SceneModel, SceneParams

from conftest import marsis_cli, plant_params


@pytest.fixture(scope="module")
def model():
    return SceneModel(plant_params(), deflection_scale=7.0)


def test_the_drawn_solids_are_the_budgets_outer_shapes(model):
    """Boxes, plates and discs of the mass budget; a box inside another (the payload in the
    platform) is not drawn; positions move to the vehicle's centre of mass."""
    names = sorted(s.name for s in model.solids)
    assert names == ["high_gain_antenna", "platform", "solar_wing_minus_z", "solar_wing_plus_z"]
    plat = next(s for s in model.solids if s.name == "platform")
    assert plat.size_m == (1.5, 1.4, 1.8)
    np.testing.assert_allclose(plat.center_body_m, -model.vehicle.com_bus_m, atol=1e-15)


def test_each_booms_last_node_is_its_tip_deflection_scaled(model):
    rng = np.random.default_rng(21)
    v = model.vehicle
    for _ in range(5):
        eta = rng.normal(0, 0.05, model.n_modes)
        tips = v.tip_deflection_body_m(eta).reshape(-1, 3)
        for b, nodes, tip in zip(model.booms(eta), model.nodes, tips):
            np.testing.assert_allclose(b.nodes_body_m[-1] - nodes.undeformed_body_m[-1], 7.0 * tip,
                                       rtol=0, atol=1e-12)
    with pytest.raises(ParameterError, match="modal coordinates"):
        model.booms(np.zeros(3))


def test_scene_rate_and_its_range():
    assert SceneParams.from_dict({"scene": {"rate_hz": 2.0}}).every_steps(0.1) == 5
    assert SceneParams.from_dict({"scene": {"rate_hz": 10.0}}).every_steps(0.1) == 1
    assert SceneParams.from_dict({"scene": {"rate_hz": 50.0}}).every_steps(0.1) == 1
    with pytest.raises(ParameterError, match="scene.rate_hz"):
        SceneParams.from_dict({"scene": {"rate_hz": 0.0}})


def test_stamp_places_of_sequences_of_stamped_messages():
    """/tf and the markers are logged at their first element's stamp; MARSIS messages at theirs."""
    from geometry_msgs.msg import TransformStamped
    from tf2_msgs.msg import TFMessage
    from marsis_sim.bag.msgdefs import schema_for
    assert stamp_offset(schema_for("tf2_msgs/msg/TFMessage")[1]) == 8
    assert stamp_offset(schema_for("visualization_msgs/msg/MarkerArray")[1]) == 8
    assert stamp_offset(schema_for("marsis_msgs/msg/AttitudeState")[1]) == 4
    assert stamp_offset(schema_for("rosgraph_msgs/msg/Clock")[1]) == 4
    assert stamp_offset(schema_for("geometry_msgs/msg/Vector3")[1]) is None
    assert stamp_offset(schema_for("std_msgs/msg/String")[1]) is None
    x = TransformStamped()
    x.header.stamp = Time(sec=1119225612, nanosec=300000000)
    assert cdr_stamp_ns(serialize_message(TFMessage(transforms=[x, TransformStamped()])), 8) == 1119225612300000000
    assert cdr_stamp_ns(serialize_message(TFMessage()), 8) is None


@pytest.mark.parametrize("rigid", [False, True])
def test_the_template_payload_is_the_full_serialisation(rigid):
    """The patched bytes decode to the message built field by field, for random frames."""
    from marsis_sim.nodes.scene_node import SceneMarkers
    m = SceneModel(plant_params(plant={"model": "rigid"}) if rigid else plant_params(), deflection_scale=3.0)
    sm = SceneMarkers(m, SceneParams())
    assert sm.template is not None
    rng = np.random.default_rng(7)
    for i in range(4):
        q = rng.normal(size=4)
        f = m.frame(rng.uniform(0, 1e4), q / np.linalg.norm(q), rng.normal(0, 0.05, m.n_modes),
                    rng.normal(size=3), rng.normal(size=m.wheel_axes_body.shape[1]))
        st = Time(sec=int(rng.integers(1e9, 2e9)), nanosec=int(rng.integers(0, 1e9)))
        fast = deserialize_message(sm.payload(f, st), MarkerArray)
        full = deserialize_message(serialize_message(sm.update(f, st)), MarkerArray)
        assert fast == full
        assert all(mk.header.stamp == st for mk in fast.markers)
    kinds = sorted(mk.ns for mk in fast.markers)
    assert kinds.count("booms") == (0 if rigid else 3) and kinds.count("torques") == 2
    assert ("hinges" in kinds) is not rigid


def test_the_torque_arrows_start_beside_the_vehicle_and_cross_no_part_of_it(model):
    """Each arrow starts outside every drawn solid, and its shaft for a torque about any body
    axis (the doublet's is about pitch, +Z: through the +Z wing from the bus's centre) stays
    clear of them; the scene's arrow ends are the anchor plus the scaled torque."""
    from marsis_sim.nodes.scene_node import SceneMarkers
    from marsis_sim.visual.scene import solid_bounds
    boxes = [solid_bounds(sol) for sol in model.solids]
    assert any(lo[2] < 3.0 < hi[2] for lo, hi in boxes)          # the +Z wing is there to be hit
    for a in model.arrow_anchors_body_m:
        for axis in np.eye(3):
            for sign in (1.0, -1.0):
                for t in np.linspace(0.0, 5.0, 201):               # up to 5 m of shaft
                    p = a + sign * t * axis
                    assert not any(np.all(p > lo) and np.all(p < hi) for lo, hi in boxes), (a, axis, t)
    sm = SceneMarkers(model, SceneParams())
    f = model.frame(1.0, [0, 0, 0, 1.0], np.zeros(model.n_modes), (0.0, 0.0, 0.33), np.zeros(3))
    arrows = [mk for mk in sm.update(f, Time(sec=1, nanosec=0)).markers if mk.ns == "torques"]
    start = np.array([[mk.points[0].x, mk.points[0].y, mk.points[0].z] for mk in arrows])
    end = np.array([[mk.points[1].x, mk.points[1].y, mk.points[1].z] for mk in arrows])
    np.testing.assert_array_equal(start, model.arrow_anchors_body_m)
    k = SceneParams().torque_arrow_m_per_nm
    np.testing.assert_allclose(end[0] - start[0], [0.0, 0.0, k * 0.33], atol=1e-12)


def test_each_boom_has_one_colour_in_the_scene_and_every_figure(model):
    from marsis_sim.analysis import mode_plots
    from marsis_sim.analysis.style import BOOM_COLOURS, rgba
    from marsis_sim.nodes.scene_node import SceneMarkers
    sm = SceneMarkers(model, SceneParams())
    for mk, b in zip(sm.booms, model.nodes):
        assert (mk.color.r, mk.color.g, mk.color.b) == pytest.approx(rgba(BOOM_COLOURS[b.name])[:3])
    assert mode_plots.COLOURS is BOOM_COLOURS
    assert len(set(BOOM_COLOURS.values())) == 3


# ---- animations ------------------------------------------------------------------------
@pytest.fixture(scope="module")
def track():
    """A closed-loop doublet of 40 s in process (the Python API's path)."""
    from marsis_sim.physics.disturbance import TorqueProfile
    from marsis_sim.physics.plant_model import PlantModel
    from marsis_sim.simulate import simulate
    from marsis_sim.visual.animate import Track
    from helpers.inprocess import adcs_controller
    from conftest import CONFIG
    p = plant_params()
    pm = PlantModel(p)
    pm.prepare(0.1)
    prof = TorqueProfile.from_dict({"profile": {"kind": "doublet", "amplitude_nm": 0.33, "pulse_s": 6.0,
                                                "start_s": 5.0, "axis_body": [0.0, 0.0, 1.0]}})
    tr = simulate(pm, 0.1, 400, adcs_controller(CONFIG, 0.1), prof)
    return Track.from_trajectory(tr, pm.sc.vehicle.params.boom_names if hasattr(pm.sc.vehicle.params, "boom_names")
                                 else [b.name for b in SceneModel(p).nodes]), p


def test_an_animation_of_an_in_process_run(track, tmp_path):
    """Frames at the chosen speed-up, every one different (the cursor and the booms move)."""
    from PIL import Image
    from marsis_sim.visual.animate import animate, nice_scale
    tr, p = track
    out = animate(tr, SceneModel(p), tmp_path / "run.gif", speed=20.0, fps=5.0, say=lambda *a: None)
    im = Image.open(out)
    assert im.n_frames == int(np.floor(tr.t_s[-1] / 20.0 * 5.0)) + 1 == 11
    assert im.size == (880, 448)
    frames = []
    for i in (0, 3, 10):
        im.seek(i)
        frames.append(np.asarray(im.convert("RGB"), dtype=int))
    assert np.abs(frames[0] - frames[1]).sum() > 0 and np.abs(frames[1] - frames[2]).sum() > 0
    s = nice_scale(tr)
    peak = np.max(np.linalg.norm(tr.tip_deflection_body_m, axis=2))
    assert s * peak <= 2.0 < 2.5 * s * peak            # a round factor: the peak at 1/10 of 20 m, at most
    assert s / 10 ** np.floor(np.log10(s)) in (1.0, 2.0, 5.0)


def test_the_cursor_of_each_frame_is_at_its_simulation_time(track):
    """Frame k shows the sample at k * speed / fps (within one sample: the first at or after
    it), the last the run's end; the frame's cursors, dots and title are at that sample's time."""
    from marsis_sim.visual.animate import frame_indices
    from marsis_sim.visual.frames_plot import FramePlot
    tr, params = track
    speed, fps = 10.0, 10.0
    idx = frame_indices(tr.t_s, speed, fps)
    dt = float(tr.t_s[1] - tr.t_s[0])
    times = tr.t_s[idx]
    assert len(idx) == int(tr.t_s[-1] / speed * fps) + 1 and times[-1] == tr.t_s[-1]
    step = tr.t_s[-1] / (len(idx) - 1)
    assert np.all(times >= np.arange(len(idx)) * step - 1e-9) and np.all(times < np.arange(len(idx)) * step + dt)
    fp = FramePlot(tr, SceneModel(params), 5.0, speed, 60)
    try:
        for i in (int(idx[3]), int(idx[-1])):
            fp.render(i)
            assert [c.get_xdata()[0] for c in fp.cursors] == [tr.t_s[i]] * 2
            assert fp.dot_p.get_xdata()[0] == tr.t_s[i]
            assert fp.dot_p.get_ydata()[0] == pytest.approx(np.rad2deg(tr.pitch_rad[i]))
            assert f"t = {tr.t_s[i]:6.1f} s" in fp.title.get_text()
    finally:
        fp.close()


def test_mp4_goes_through_ffmpeg_or_falls_back_to_gif(track, tmp_path, monkeypatch):
    """No encoder: one line, and a GIF. An encoder (here a stand-in on the PATH that checks what
    it is sent): every frame's RGBA bytes through its stdin, with the frame size it is told."""
    from marsis_sim.visual import animate as A
    tr, p = track
    said = []
    monkeypatch.setenv("PATH", str(tmp_path / "empty"))
    out = A.animate(tr, SceneModel(p), tmp_path / "run.mp4", speed=40.0, fps=2.0, say=said.append)
    assert out.suffix == ".gif" and out.exists() and len(said) == 1 and "no MP4 encoder" in said[0]
    bindir = tmp_path / "bin"
    bindir.mkdir()
    fake = bindir / "ffmpeg"
    fake.write_text(f"#!{sys.executable}\nimport sys\nargs = sys.argv\nw, h = map(int, args[args.index('-s') + 1]"
                    ".split('x'))\nn = len(sys.stdin.buffer.read())\nassert n % (w * h * 4) == 0, n\n"
                    "open(args[-1], 'w').write(str(n // (w * h * 4)))\n")
    fake.chmod(fake.stat().st_mode | stat.S_IEXEC)
    monkeypatch.setenv("PATH", f"{bindir}{os.pathsep}{os.environ['PATH']}")
    out = A.animate(tr, SceneModel(p), tmp_path / "run2.mp4", speed=40.0, fps=2.0, say=said.append)
    assert out.suffix == ".mp4" and int(out.read_text()) == int(np.floor(tr.t_s[-1] / 40.0 * 2.0)) + 1


def test_bad_animation_input_is_one_line(track, tmp_path):
    from marsis_sim.visual.animate import Track, animate
    tr, p = track
    m = SceneModel(p)
    for kw, match in (({"out": "/proc/no/run.gif"}, "cannot be written"), ({"out": tmp_path / "a.avi"}, "allowed"),
                      ({"out": tmp_path / "a.gif", "speed": 0.0}, "--speed"),
                      ({"out": tmp_path / "a.gif", "scale": -1.0}, "--scale")):
        with pytest.raises(ParameterError, match=match):
            animate(tr, m, **kw, say=lambda *a: None)
    with pytest.raises(ParameterError, match="rigid"):
        animate(tr, SceneModel(plant_params(plant={"model": "rigid"})), tmp_path / "r.gif", say=lambda *a: None)
    with pytest.raises(ParameterError, match="an animation needs two"):
        Track(tr.t_s[:1], tr.q_lvlh_to_body[:1], tr.pitch_rad[:1], tr.modal_coordinates[:1],
              tr.tip_deflection_body_m[:1], tr.boom_names)
    r = marsis_cli("animate", str(tmp_path / "no_such_bag"))
    assert r.returncode != 0 and len(r.stderr.strip().splitlines()) == 1 and "Traceback" not in r.stderr
    r = marsis_cli("modes", "--plot", str(tmp_path / "m"), "--mode", "999")
    assert r.returncode != 0 and len(r.stderr.strip().splitlines()) == 1 and "999" in r.stderr
