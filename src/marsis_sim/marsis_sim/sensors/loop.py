"""The flown sensors in the in-process loop: what the sensors node publishes of each step,
in the form the flight software reads it (the ROS tier's arithmetic, stamps included, so that
a case run in process and the same case through ROS give the same numbers, bit for bit).

Per step k the flight software gets ``FlightInputs``: the gyro samples of the period that
ends then and the star tracker measurements delivered in it, each with its time on the
software's clock (whole nanoseconds since step 0, as its messages' stamps give it), the
navigation solution's LVLH frame and rates, and the wheels' momenta.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

from ..physics.epoch import ros_parts, sim_parts
from .suite import SensorSuite, sun_direction_mci


@dataclass
class FlightInputs:
    gyro: list = field(default_factory=list)          # (t_s, mean rate (3,) [rad/s], gyro axes)
    trackers: list = field(default_factory=list)      # (name, t_tag_s, valid, q_mci_to_tracker)
    sun: list = field(default_factory=list)           # (name, t_s, valid, sun_body (3,) or zeros)
    q_mci_to_lvlh: np.ndarray | None = None
    lvlh_rate_rad_s: float = 0.0
    lvlh_accel_rad_s2: float = 0.0
    wheel_momentum_nms: np.ndarray | None = None
    r_mci_m: np.ndarray | None = None                  # the navigation solution's orbit, as OrbitState
    v_mci_m_s: np.ndarray | None = None


def _ns(t_s: float, epoch: int) -> int:
    sec, ns = ros_parts(t_s, epoch)
    return sec * 1_000_000_000 + ns


class FlownSensing:
    """The sensors node of one case, in process: :meth:`inputs` of each step's plant outputs."""

    def __init__(self, params: Mapping, dt: float, mars_radius_m: float, epoch_ns: int = 0):
        self.suite = SensorSuite(params, dt, mars_radius_m, sun_direction_mci(params))
        self.dt, self.epoch = float(dt), int(epoch_ns)
        self.k = 0
        self.prev_rate = None
        self.t0_ns = None

    def inputs(self, out) -> FlightInputs:
        """The flight software's inputs of the next step from that step's plant outputs (one
        case's :class:`~marsis_sim.physics.outputs.PlantOutputs`)."""
        k, self.k = self.k, self.k + 1
        frame_ns = _ns(out.t_s, self.epoch)                    # the plant's stamp of this step
        if self.t0_ns is None:
            self.t0_ns = frame_ns - int(round(k * self.dt * 1e9))
        fi = FlightInputs(q_mci_to_lvlh=np.asarray(out.orbit.q_mci_to_lvlh, dtype=float),
                          lvlh_rate_rad_s=out.orbit.lvlh_rate_rad_s, lvlh_accel_rad_s2=out.orbit.lvlh_accel_rad_s2,
                          wheel_momentum_nms=np.asarray(out.wheel_momentum_nms, dtype=float),
                          r_mci_m=np.asarray(out.orbit.r_mci_m, dtype=float),
                          v_mci_m_s=np.asarray(out.orbit.v_mci_m_s, dtype=float))
        w = np.asarray(out.omega_body_mci_rad_s, dtype=float)
        if k > 0:
            sec, ns = sim_parts(*divmod(frame_ns, 1_000_000_000), self.epoch)
            r = self.suite.step(k - 1, sec + ns * 1e-9, self.prev_rate, w, np.asarray(out.q_mci_to_body, dtype=float),
                                np.asarray(out.orbit.r_mci_m, dtype=float))
            clock = lambda t: (_ns(t, self.epoch) - self.t0_ns) * 1e-9   # noqa: E731  (through the stamps)
            # the rate as the Imu message carries it: its three float64 components
            fi.gyro = [(clock(t), np.array([float(x) for x in np.asarray(d) / self.suite.gyro.dt]))
                       for t, d in r.gyro]
            fi.trackers = [(name, clock(m.t_s), bool(m.valid), np.array([float(x) for x in m.q_mci_to_st]))
                           for name, m in r.trackers]
            fi.sun = [(name, clock(t), bool(m.valid), np.array([float(x) for x in m.sun_body]) if m.valid
                       else np.zeros(3)) for name, t, m in r.sun]
        self.prev_rate = w
        return fi
