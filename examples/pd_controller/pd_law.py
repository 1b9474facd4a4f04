"""The PD law of pd_controller.py, without ROS: the node calls it for every state, and a
campaign calls it in process (``campaign.controller: pd_law.py:controller``), so that one
controller runs in both tiers and gives the same torques, to the bit.

    theta = 2 sign(q_w) q_xyz        small-angle error vector, body axes [rad]
    T     = -Kp theta - Kd omega_body_lvlh     torque wanted on the bus [N m]
    u     = -pinv(A) T               wheel motor torques, A = the wheels' spin axes (3 x N)
"""
import pathlib

import numpy as np
import yaml

GAINS = pathlib.Path(__file__).with_name("gains.yaml")


def load_gains(path=GAINS):
    """``{"kp_nm_per_rad": [x, y, z], "kd_nms_per_rad": [x, y, z]}`` from a gains file."""
    return yaml.safe_load(pathlib.Path(path).read_text())


def axes_pinv(axes) -> np.ndarray:
    """pinv(A) of the wheels' spin axes, given as N rows (x, y, z), as WheelState lists them."""
    return np.linalg.pinv(np.ascontiguousarray(np.asarray(axes, dtype=float).T))


def motor_torques(q_lvlh_to_body, omega_body_lvlh_rad_s, kp, kd, pinv) -> np.ndarray:
    """The wheel motor torques [N m] for an attitude (scalar-last quaternion) and body rate."""
    x, y, z, w = (float(v) for v in q_lvlh_to_body)
    theta = 2.0 * np.sign(w or 1.0) * np.array([x, y, z])
    torque = -kp * theta - kd * np.array([float(v) for v in omega_body_lvlh_rad_s])
    return -pinv @ torque


def body_rate_lvlh(omega_body_mci_rad_s, q_lvlh_to_body, lvlh_rate_rad_s) -> np.ndarray:
    """The body's rate relative to LVLH [rad/s, body axes] from its inertial rate: less the LVLH
    frame's rate ``lvlh_rate_rad_s`` (OrbitState) about LVLH z, that axis in body axes."""
    x, y, z, w = (float(v) for v in q_lvlh_to_body)
    z_body = np.array([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)])
    return np.array([float(v) for v in omega_body_mci_rad_s]) - lvlh_rate_rad_s * z_body


def controller(parameters, step_s):
    """The campaign's in-process factory: ``step(outputs) -> motor torques`` (the plant's
    outputs of a step); ``parameters`` (the replaced node's) are not used: the gains come
    from gains.yaml, as the node reads them."""
    g = load_gains()
    kp, kd = np.asarray(g["kp_nm_per_rad"], float), np.asarray(g["kd_nms_per_rad"], float)
    pinv = {}

    def step(out):
        if "A" not in pinv:                     # the node takes it from the first WheelState
            pinv["A"] = axes_pinv(np.asarray(out.wheel_axes_body).T)
        return motor_torques(out.q_lvlh_to_body, out.omega_body_lvlh_rad_s, kp, kd, pinv["A"])

    step.applied = {"kp_nm_per_rad": kp.tolist(), "kd_nms_per_rad": kd.tolist()}
    return step
