"""Scene node: the spacecraft in 3D for RViz, Foxglove and the bag, off the lock-step path.

Every ``1 / (scene.rate_hz * step_s)`` plant steps it publishes a ``visualization_msgs/MarkerArray``
on ``/marsis/scene`` (the bus and its appendages from the mass budget, each boom as a line strip
through its nodes with the deflection scaled by ``scene.deflection_scale``, the hinges, the
disturbance and wheel torques as arrows, the scale in a text marker) and a ``tf2_msgs/TFMessage``
on ``/tf`` (``mci`` -> ``lvlh`` -> ``body``), stamped with the step's simulation time.

It never slows the loop and the loop never waits for it: it reads the plant's ``StateSample``,
which the plant publishes only every that many steps (the launcher sets the plant's
``loop.sample_every_steps`` from the scene's rate), never the four per-step topics (each reader
of a per-step topic costs the loop some 4 % here); a sample it misses is a frame skipped. The
vehicle it draws is the plant's (the launcher hands it the plant's parameters).
"""
from __future__ import annotations

if __name__ == "__main__":      # launched: a stop during the imports below is kept (nodes.hold_stop_signals)
    from marsis_sim.nodes import hold_stop_signals
    hold_stop_signals()

import time

import numpy as np
from geometry_msgs.msg import Point, TransformStamped
from marsis_msgs.msg import StateSample
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import serialize_message
from std_msgs.msg import ColorRGBA
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import Marker, MarkerArray

from ..analysis.style import boom_colour, rgba
from ..bag.cdr_padding import PaddingZeroer
from ..bag.cdr_template import TemplateError
from ..params import require
from ..physics.epoch import epoch_ns, sim_parts
from ..physics.frames import from_dcm
from ..physics.vehicle.shapes import axis_basis
from ..visual.scene import SceneModel, SceneParams
from .common import SAMPLE_QOS, exit_now, node_params, quat, run, vec3

#: at its stop: drawing the samples still on their way until none came for DRAIN_QUIET_S, or,
#: while the run's last one (the launcher says its step) has not come, for DRAIN_LATE_S (a run
#: cut short never sends it); at most DRAIN_MAX_S
DRAIN_QUIET_S, DRAIN_LATE_S, DRAIN_MAX_S = 0.02, 0.5, 3.0
#: as tf2's broadcaster and RViz's marker display
OUTPUT_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=100, reliability=ReliabilityPolicy.RELIABLE,
                        durability=DurabilityPolicy.VOLATILE)
COLORS = {"bus": (0.85, 0.7, 0.3, 1.0), "plate": (0.1, 0.2, 0.6, 1.0), "disc": (0.9, 0.9, 0.9, 1.0),
          "boom": (1.0, 0.45, 0.0, 1.0), "hinge": (0.2, 0.2, 0.2, 1.0), "disturbance": (0.9, 0.1, 0.1, 1.0),
          "wheels": (0.1, 0.7, 0.2, 1.0), "text": (1.0, 1.0, 1.0, 1.0)}


def _color(name: str) -> ColorRGBA:
    r, g, b, a = COLORS[name]
    return ColorRGBA(r=r, g=g, b=b, a=a)


def _point(p) -> Point:
    return Point(x=float(p[0]), y=float(p[1]), z=float(p[2]))


class SceneNode(Node):
    def __init__(self, **node_options):
        super().__init__("scene", automatically_declare_parameters_from_overrides=True, **node_options)
        self.exit_code = None
        p = node_params(self)
        self.sp = SceneParams.from_dict(p)
        self.dt = require(p, "step_s", 1e-4, 10.0)
        self.epoch = epoch_ns(p.get("epoch_utc"))
        self.model = SceneModel(p, deflection_scale=self.sp.deflection_scale)
        self.every = self.sp.every_steps(self.dt)
        self.last_step = require(p, "scene.last_sample_step", -1, 1e12, kind=int, default=-1)   # -1: not known
        self.seen_step = -1
        self.markers = SceneMarkers(self.model, self.sp)
        self.frames_tf = SceneFrames()
        self.frames = self.received = 0
        # its outputs before its input: the plant's start gate waits for this reader, and then
        # also for the recorder to read these (a frame before that would not be in the bag)
        self.pub_scene = self.create_publisher(MarkerArray, require(p, "scene.topics.scene", kind=str,
                                                                    default="/marsis/scene"), OUTPUT_QOS)
        self.pub_tf = self.create_publisher(TFMessage, require(p, "scene.topics.tf", kind=str, default="/tf"),
                                            OUTPUT_QOS)
        self.create_subscription(StateSample, require(p, "scene.inputs.sample", kind=str, default="/marsis/state_sample"),
                                 self.on_sample, SAMPLE_QOS)    # a late or slow scene loses samples, never holds the plant
        self.cpu_ready_s = time.process_time()
        self.get_logger().info(f"scene ready: every {self.every} steps ({self.sp.rate_hz:g} Hz simulation time), "
                               f"deflection x{self.sp.deflection_scale:g}")

    # ---- inputs --------------------------------------------------------------------------
    def on_sample(self, m: StateSample) -> None:
        self.received += 1
        self.seen_step = max(self.seen_step, m.step)
        if m.step % self.every == 0:
            self.draw(m)

    # ---- outputs -------------------------------------------------------------------------
    def draw(self, m: StateSample) -> None:
        st = m.header.stamp
        sec, ns = sim_parts(st.sec, st.nanosec, self.epoch)
        q, d = m.q_lvlh_to_body, m.disturbance_body_nm
        f = self.model.frame(sec + ns * 1e-9, [q.x, q.y, q.z, q.w], m.modal_coordinates, [d.x, d.y, d.z],
                             m.wheel_applied_torque_nm)
        self.pub_tf.publish(self.frames_tf.payload(f, st))
        self.pub_scene.publish(self.markers.payload(f, st))
        self.frames += 1

    def on_shutdown(self, executor=None, _local_nodes=None) -> None:
        # the stop comes as the plant ends: the run's last samples may still be in the queue;
        # drawn until none came for DRAIN_QUIET_S (the recorder waits for these writers to go)
        if executor is not None:
            t0 = last = time.monotonic()
            n = self.received

            def waiting() -> bool:
                late = self.last_step >= 0 and self.seen_step < self.last_step
                return time.monotonic() - last < (DRAIN_LATE_S if late else DRAIN_QUIET_S)
            while waiting() and time.monotonic() - t0 < DRAIN_MAX_S:
                executor.spin_once(timeout_sec=0.01)
                if self.received != n:
                    n, last = self.received, time.monotonic()
        self.get_logger().info(f"scene: {self.frames} frames drawn of {self.received} samples, "
                               f"{time.process_time() - self.cpu_ready_s:.2f} s of CPU after it was ready")


class SceneFrames:
    """``mci`` -> ``lvlh`` -> ``body`` as one TFMessage, its bytes a patched template (as the
    markers'), checked against the full serialisation."""

    def __init__(self):
        from builtin_interfaces.msg import Time
        from ..bag.cdr_template import CdrTemplate, sentinel_doubles, sentinel_stamp
        s = [sentinel_doubles(7, 30 + i) for i in range(2)]
        msg = TFMessage(transforms=[_transform(Time(sec=sentinel_stamp(i)[0], nanosec=sentinel_stamp(i)[1]),
                                               parent, child, v[:3], v[3:])
                                    for i, ((parent, child), v) in enumerate(zip((("mci", "lvlh"), ("lvlh", "body")), s))])
        self.template = None
        # every payload's padding zeroed (the serialiser leaves it as the buffer held it), so that
        # two identical runs record the same bytes
        self.zero = PaddingZeroer("tf2_msgs/msg/TFMessage")
        try:
            t = CdrTemplate(self.zero(serialize_message(msg)))
            for i, v in enumerate(s):
                t.doubles(v, f"transform {i}")
                t.stamp(*sentinel_stamp(i), f"stamp {i}")
            st = Time(sec=1119225612, nanosec=300000000)
            vals = [np.array([3.6e6, -564.4, -8847.0, 0.1, -0.2, 0.3, 0.927]), np.array([0, 0, 0, 0.01, 0.02, -0.03, 0.9993])]
            full = TFMessage(transforms=[_transform(st, "mci", "lvlh", vals[0][:3], vals[0][3:]),
                                         _transform(st, "lvlh", "body", vals[1][:3], vals[1][3:])])
            if t.fill(vals, (st.sec, st.nanosec)) != self.zero(serialize_message(full)):
                raise TemplateError("the template's transforms differ from the full serialisation")
            self.template = t
        except TemplateError:
            pass

    def payload(self, f, st) -> bytes:
        if self.template is None:
            return self.zero(serialize_message(TFMessage(transforms=[
                _transform(st, "mci", "lvlh", f.r_mci_m, f.q_mci_to_lvlh),
                _transform(st, "lvlh", "body", (0.0, 0.0, 0.0), f.q_lvlh_to_body)])))
        return self.template.fill([np.concatenate([f.r_mci_m, f.q_mci_to_lvlh]),
                                   np.concatenate([np.zeros(3), f.q_lvlh_to_body])], (st.sec, st.nanosec))


def _transform(st, parent: str, child: str, t, q) -> TransformStamped:
    x = TransformStamped()
    x.header.stamp, x.header.frame_id, x.child_frame_id = st, parent, child
    x.transform.translation = vec3(t)
    x.transform.rotation = quat(q)
    return x


class SceneMarkers:
    """The markers of the scene, built once and updated in place for each frame (a frame costs
    its serialisation, about 40 us per marker here, so the scene has few markers: the bus's
    boxes of one size in one list, the booms, their hinges in one list, two arrows, a text)."""

    def __init__(self, model: SceneModel, sp: SceneParams):
        self.model, self.sp = model, sp
        self.array = MarkerArray()
        out = self.array.markers

        def marker(ns: str, i: int, kind: int, color: str) -> Marker:
            mk = Marker(ns=ns, id=i, type=kind, action=Marker.ADD)
            mk.header.frame_id = "body"
            mk.pose.orientation.w = 1.0
            mk.color = _color(color)
            out.append(mk)
            return mk
        boxes: dict[tuple, list] = {}
        for s in model.solids:
            if s.shape == "disc":
                mk = marker("bus", len(out), Marker.CYLINDER, "disc")
                mk.pose.orientation = quat(from_dcm(axis_basis(s.axis_body)))   # its z axis on the disc's
                mk.scale = vec3((2 * s.radius_m, 2 * s.radius_m, 0.02))
                mk.pose.position = _point(s.center_body_m)
            else:
                boxes.setdefault(tuple(max(v, 0.01) for v in s.size_m), []).append(s.center_body_m)
        for size, centers in boxes.items():
            mk = marker("bus", len(out), Marker.CUBE_LIST, "bus" if min(size) > 0.1 else "plate")
            mk.scale = vec3(size)
            mk.points = [_point(c) for c in centers]
        self.booms = []
        for i, b in enumerate(model.nodes):
            mk = marker("booms", i, Marker.LINE_STRIP, "boom")
            mk.color = ColorRGBA(**dict(zip("rgba", rgba(boom_colour(b.name)))))    # as every figure's
            mk.scale.x = 0.06
            mk.points = [Point() for _ in b.x_m]
            self.booms.append(mk)
        self.hinges = marker("hinges", 0, Marker.SPHERE_LIST, "hinge") if model.nodes else None
        if self.hinges is not None:
            self.hinges.scale = vec3((0.15, 0.15, 0.15))
            self.hinges.points = [Point() for b in model.nodes for _ in range(int(b.hinge.sum()))]
        self.arrows = []
        for i, name in enumerate(("disturbance", "wheels")):
            mk = marker("torques", i, Marker.ARROW, name)
            mk.scale = vec3((0.08, 0.16, 0.25))
            mk.points = [_point(model.arrow_anchors_body_m[i]), Point()]      # from beside the vehicle
            self.arrows.append(mk)
        self.label = marker("labels", 0, Marker.TEXT_VIEW_FACING, "text")
        self.label.pose.position.y = -1.6
        self.label.scale.z = 0.4
        self.headers = [mk.header for mk in out]
        self.zero = PaddingZeroer("visualization_msgs/msg/MarkerArray")       # (as SceneFrames')
        self.template = None
        try:
            self.template = self._template()
        except TemplateError:
            pass                         # (the full serialisation, slower, for every frame)

    def text(self, f) -> str:
        """The label, of one length whatever the time (the template keeps its place)."""
        k = self.sp.torque_arrow_m_per_nm
        return (f"t = {f.t_s:9.1f} s   booms' deflection x{self.sp.deflection_scale:g}   torque arrows "
                f"{k:g} m per N m (red: disturbance, green: wheels on the bus)" if f.booms else
                f"t = {f.t_s:9.1f} s   rigid vehicle   torque arrows {k:g} m per N m")

    def _values(self, f) -> list:
        k = self.sp.torque_arrow_m_per_nm
        vals = [b.nodes_body_m for b in f.booms]
        if self.hinges is not None:
            vals.append(np.concatenate([b.nodes_body_m[b.hinge] for b in f.booms]))
        a = self.model.arrow_anchors_body_m
        return vals + [a[0] + k * np.asarray(f.disturbance_body_nm, float),
                       a[1] + k * np.asarray(f.wheel_torque_on_bus_body_nm, float)]

    def _template(self):
        """The serialised array with sentinels in every changing field, their places found;
        checked against the full serialisation of a frame."""
        from builtin_interfaces.msg import Time
        from ..visual.scene import Boom, Frame
        from ..bag.cdr_template import CdrTemplate, sentinel_doubles, sentinel_stamp
        m = self.model
        fake = [sentinel_doubles(3 * len(b.x_m), j).reshape(-1, 3) for j, b in enumerate(m.nodes)]
        f = Frame(0.0, np.zeros(3), np.array([0, 0, 0, 1.0]), np.array([0, 0, 0, 1.0]),
                  tuple(Boom(b.name, p, b.hinge) for b, p in zip(m.nodes, fake)),
                  np.zeros(3), np.zeros(3))
        hinge = np.concatenate([p[b.hinge] for b, p in zip(m.nodes, fake)]) if m.nodes else None
        if hinge is not None:                 # distinct from the booms' own nodes
            hinge = sentinel_doubles(hinge.size, 10).reshape(-1, 3)
        self.update(f, Time(sec=0, nanosec=0))
        if hinge is not None:
            for pt, (x, y, z) in zip(self.hinges.points, hinge.tolist()):
                pt.x, pt.y, pt.z = x, y, z
        for mk, key in zip(self.arrows, (20, 21)):
            mk.points[1].x, mk.points[1].y, mk.points[1].z = sentinel_doubles(3, key).tolist()
        blocks = [b.nodes_body_m for b in f.booms] + ([hinge] if hinge is not None else []) + \
            [sentinel_doubles(3, 20), sentinel_doubles(3, 21)]
        for h, i in zip(self.headers, range(len(self.headers))):
            h.stamp = Time(sec=sentinel_stamp(i)[0], nanosec=sentinel_stamp(i)[1])
        sentinel_text = "~" * len(self.text(f))
        self.label.text = sentinel_text
        t = CdrTemplate(self.zero(serialize_message(self.array)))
        for i, v in enumerate(blocks):
            t.doubles(np.asarray(v).ravel(), f"block {i}")
        for i in range(len(self.headers)):
            t.stamp(*sentinel_stamp(i), f"stamp {i}")
        t.text(sentinel_text, "label")
        # the check: a frame of real values, both ways
        rng = np.random.default_rng(0)
        eta = rng.normal(0.0, 0.01, m.n_modes)
        g = m.frame(12.3, [0.01, -0.02, 0.03, 0.9993], eta, (0.0, 0.0, 0.33), rng.normal(size=m.wheel_axes_body.shape[1]))
        st = Time(sec=1119225612, nanosec=300000000)
        fast = t.fill(self._values(g), (st.sec, st.nanosec), [self.text(g)])
        if fast != self.zero(serialize_message(self.update(g, st))):
            raise TemplateError("the template's frame differs from the full serialisation")
        return t

    def payload(self, f, st) -> bytes:
        """The serialised array of frame ``f`` stamped ``st`` (the template's, else the full way)."""
        if self.template is None:
            return self.zero(serialize_message(self.update(f, st)))
        return self.template.fill(self._values(f), (st.sec, st.nanosec), [self.text(f)])

    def update(self, f, st) -> MarkerArray:
        """The array for frame ``f`` (:class:`..visual.scene.Frame`) stamped ``st``."""
        for h in self.headers:
            h.stamp = st
        hinge_pts = iter(self.hinges.points) if self.hinges is not None else iter(())
        for mk, b in zip(self.booms, f.booms):
            for pt, (x, y, z) in zip(mk.points, b.nodes_body_m.tolist()):
                pt.x, pt.y, pt.z = x, y, z
            for x, y, z in b.nodes_body_m[b.hinge].tolist():
                pt = next(hinge_pts)
                pt.x, pt.y, pt.z = x, y, z
        k = self.sp.torque_arrow_m_per_nm
        for mk, a, tau in zip(self.arrows, self.model.arrow_anchors_body_m,
                              (f.disturbance_body_nm, f.wheel_torque_on_bus_body_nm)):
            end = mk.points[1]
            end.x, end.y, end.z = (float(x) + k * float(v) for x, v in zip(a, tau))
        self.label.text = self.text(f)
        return self.array


def main(args=None):
    exit_now(run(SceneNode, args))


if __name__ == "__main__":
    main()
