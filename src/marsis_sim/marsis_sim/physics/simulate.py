"""The lock-step loop in one process, without ROS: plant, disturbance and a controller
called in the same order and with the same holds as the nodes use.

Step k: the plant's outputs at ``t_k`` go to the controller, which returns the wheel motor
torques for ``[t_k, t_k + dt)``; the disturbance is the profile's value at ``t_k + dt/2``
(the disturbance node's convention, from ``t_k`` in whole nanoseconds as the state message
stamps it); the plant integrates to ``t_{k+1}``. Used by the
benchmarks, the tests and the audit; a controller is any callable, so that the flight
software (which this package does not import) is plugged in by the caller.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from .disturbance import TorqueProfile, sample_time_s, stamp_parts
from .plant_model import PlantModel, PlantOutputs

Controller = Callable[[PlantOutputs], np.ndarray]


@dataclass
class Trajectory:
    """Samples at ``t_k``, k = 0..n (SI units; angles relative to LVLH, Z-X-Y sequence)."""

    t_s: np.ndarray
    euler_rad: np.ndarray                 # (n+1) x 3: roll, pitch, yaw
    omega_body_mci_rad_s: np.ndarray      # (n+1) x 3
    wheel_speed_rad_s: np.ndarray         # (n+1) x N
    wheel_momentum_nms: np.ndarray        # (n+1) x N, relative spin momentum
    tip_deflection_body_m: np.ndarray     # (n+1) x booms x 3
    modal_coordinates: np.ndarray         # (n+1) x modes
    disturbance_nm: np.ndarray            # n x 3, torque on the bus over [t_k, t_k+1)
    wheel_torque_saturated: np.ndarray    # (n+1) x N, as the wheel state message flags them
    wheel_momentum_saturated: np.ndarray  # (n+1) x N


def simulate(model: PlantModel, dt: float, n_steps: int, controller: Controller | None = None,
             disturbance: TorqueProfile | None = None) -> Trajectory:
    """Run ``n_steps`` control periods of ``dt`` [s] and return the sampled trajectory."""
    model.prepare(dt)
    outs = [model.outputs()]
    dist = np.zeros((n_steps, 3))
    zero = np.zeros(model.n_wheels)
    for k in range(n_steps):
        u = zero if controller is None else np.asarray(controller(outs[-1]), dtype=float)
        dw = de = None
        if disturbance is not None:
            tau = disturbance.torque_body_nm(sample_time_s(*stamp_parts(model.t), dt))
            dist[k] = tau
            if disturbance.route == "wheels":
                dw = tau
            else:
                de = tau
        model.step(dt, u, dw, de)
        outs.append(model.outputs())
    return Trajectory(
        np.array([o.t_s for o in outs]), np.array([o.euler_rad for o in outs]),
        np.array([o.omega_body_mci_rad_s for o in outs]),
        np.array([o.wheel_speed_rad_s for o in outs]),
        np.array([o.wheel_momentum_nms for o in outs]),
        np.array([o.boom_tip_deflection_body_m for o in outs]),
        np.array([o.modal_coordinates for o in outs]), dist,
        np.array([o.wheel_torque_saturated for o in outs]), np.array([o.wheel_momentum_saturated for o in outs]))
