"""Sensors node: what the flight software's sensors measure of the truth, once per plant step
(``sensors: flown``; the logic is :class:`marsis_sim.sensors.suite.SensorSuite`, the in-process
loop's too).

It answers each plant state k (``AttitudeState`` and ``OrbitState`` of the same step) with one
``marsis_msgs/SensorFrame``: the gyros' samples of the period that ends then (the mean rate over
each sample interval in the gyros' axes, stamped at the interval's end), the star tracker
measurements delivered in that period (each stamped with the time it was taken) and the sun
sensors' measurements taken at its end; the flight software answers step k from it. Then the
same gyro samples one by one as ``sensor_msgs/Imu`` on ``/marsis/sensors/gyro`` (no
orientation, ``orientation_covariance[0] = -1`` as the message defines), for any other reader.
"""
from __future__ import annotations

if __name__ == "__main__":      # launched: a stop during the imports below is kept (nodes.hold_stop_signals)
    from marsis_sim.nodes import hold_stop_signals
    hold_stop_signals()

import numpy as np
from marsis_msgs.msg import AttitudeState, OrbitState, SensorFrame, StarTrackerMeasurement, SunSensorMeasurement
from rclpy.node import Node
from sensor_msgs.msg import Imu

from ..params import require
from ..physics.epoch import epoch_ns, sim_parts
from ..sensors.suite import SensorSuite
from .common import STATE_QOS, exit_now, node_params, quat, run, stamp, to_array, vec3

STATUS = {"": StarTrackerMeasurement.STATUS_OK, "sun": StarTrackerMeasurement.STATUS_SUN_EXCLUSION,
          "mars": StarTrackerMeasurement.STATUS_MARS_EXCLUSION, "blinded": StarTrackerMeasurement.STATUS_BLINDED}
SUN_STATUS = {"": SunSensorMeasurement.STATUS_OK, "field_of_view": SunSensorMeasurement.STATUS_FIELD_OF_VIEW,
              "eclipse": SunSensorMeasurement.STATUS_ECLIPSE}


class SensorsNode(Node):
    def __init__(self, **node_options):
        super().__init__("sensors", automatically_declare_parameters_from_overrides=True, **node_options)
        self.exit_code = None
        p = node_params(self)
        self.suite = SensorSuite.from_node_parameters(p)
        self.dt = self.suite.dt
        self.epoch = epoch_ns(p.get("epoch_utc"))
        t = lambda k, d: require(p, f"topics.{k}", kind=str, default=d)  # noqa: E731
        self.inbox: dict[int, dict] = {}
        self.prev_rate: np.ndarray | None = None
        self.prev_step = -1
        # composed with the plant, these are delivered in process (nodes.container.link_in_process)
        self.in_process_inputs = [
            self.create_subscription(AttitudeState, t("attitude", "/marsis/attitude"),
                                     lambda m: self.on_input("attitude", m), STATE_QOS),
            self.create_subscription(OrbitState, t("orbit", "/marsis/orbit"), lambda m: self.on_input("orbit", m),
                                     STATE_QOS)]
        self.pub_gyro = self.create_publisher(Imu, t("gyro", "/marsis/sensors/gyro"), STATE_QOS)
        self.pub_frame = self.create_publisher(SensorFrame, t("frame", "/marsis/sensors/frame"), STATE_QOS)
        cov = (self.suite.gyro.p.angle_random_walk_rad_sqrt_s ** 2) / self.suite.gyro.dt
        self.rate_cov = [cov, 0.0, 0.0, 0.0, cov, 0.0, 0.0, 0.0, cov]
        self.get_logger().info(f"sensors ready: gyros at {self.suite.gyro.p.sample_rate_hz:g} Hz, "
                               f"{len(self.suite.trackers)} star trackers")

    def on_input(self, key: str, msg) -> None:
        box = self.inbox.setdefault(msg.step, {})
        box[key] = msg
        if len(box) == 2:
            del self.inbox[msg.step]
            self.measure(msg.step, box["attitude"], box["orbit"])

    def measure(self, k: int, att: AttitudeState, orb: OrbitState) -> None:
        if k != self.prev_step + 1:
            raise RuntimeError(f"sensors: state of step {k} after step {self.prev_step}: the lock step is broken")
        self.prev_step = k
        w = to_array(att.omega_body_mci_rad_s)
        frame = SensorFrame(step=k)
        frame.header.stamp, frame.header.frame_id = att.header.stamp, "body"
        gyro = []
        if k > 0:
            sec, ns = sim_parts(att.header.stamp.sec, att.header.stamp.nanosec, self.epoch)
            t_end = sec + ns * 1e-9
            q = att.q_mci_to_body
            p = orb.position_mci_m
            r = self.suite.step(k - 1, t_end, self.prev_rate, w, np.array([q.x, q.y, q.z, q.w]),
                                np.array([p.x, p.y, p.z]))
            for t_s, dth in r.gyro:
                st = stamp(t_s, self.epoch)
                rate = [float(x) for x in np.asarray(dth) / self.suite.gyro.dt]
                gyro.append((st, rate))
                frame.gyro_stamp_ns.append(st.sec * 1_000_000_000 + st.nanosec)
                frame.gyro_rate_rad_s.extend(rate)
            frame.gyro_samples = len(r.gyro)
            for name, meas in r.trackers:
                st = StarTrackerMeasurement(tracker=name, valid=bool(meas.valid), status=STATUS[meas.why],
                                            q_mci_to_tracker=quat(meas.q_mci_to_st))
                st.header.stamp, st.header.frame_id = stamp(meas.t_s, self.epoch), name
                frame.star_trackers.append(st)
            for name, t_s, sm in r.sun:
                ss = SunSensorMeasurement(sensor=name, valid=bool(sm.valid), status=SUN_STATUS[sm.why],
                                          sun_body=vec3(sm.sun_body if sm.valid else (0.0, 0.0, 0.0)))
                ss.header.stamp, ss.header.frame_id = stamp(t_s, self.epoch), name
                frame.sun_sensors.append(ss)
        self.prev_rate = w
        self.pub_frame.publish(frame)            # the flight software's input first: on the loop's path
        for st, rate in gyro:                    # then the same samples for any other reader
            m = Imu()
            m.header.stamp, m.header.frame_id = st, "gyro"
            m.orientation_covariance[0] = -1.0                       # no orientation
            m.angular_velocity = vec3(rate)
            m.angular_velocity_covariance = self.rate_cov
            m.linear_acceleration_covariance[0] = -1.0               # no accelerometers
            self.pub_gyro.publish(m)


def main(args=None):
    exit_now(run(SensorsNode, args))


if __name__ == "__main__":
    main()
