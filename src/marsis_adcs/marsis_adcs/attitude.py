"""Attitude arithmetic of the flight software (its own, independent of the truth model).

Quaternions are scalar last ``[x, y, z, w]`` (geometry_msgs); ``q_a_to_b`` carries frame a
onto frame b and its matrix maps b-coordinates to a-coordinates. The error convention is
the paper's eigenaxis form: ``theta * lambda`` is the rotation that takes the estimated
body attitude onto the commanded one, in body axes.
"""
from __future__ import annotations

import numpy as np


def quat_product(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Hamilton product p * q (scalar last), written with vector algebra."""
    (a, b, c), pw = p[:3], p[3]
    (d, e, f), qw = q[:3], q[3]
    return np.array([pw * d + qw * a + (b * f - c * e), pw * e + qw * b + (c * d - a * f),
                     pw * f + qw * c + (a * e - b * d), pw * qw - (a * d + b * e + c * f)])


def quat_inverse(q: np.ndarray) -> np.ndarray:
    return np.array([-q[0], -q[1], -q[2], q[3]]) / float(np.dot(q, q))


def rotate_to_body(q_ref_to_body: np.ndarray, v_ref: np.ndarray) -> np.ndarray:
    """Coordinates in body of a vector given in the reference frame: ``q^-1 * v * q``."""
    vq = np.concatenate([v_ref, [0.0]])
    return quat_product(quat_product(quat_inverse(q_ref_to_body), vq), q_ref_to_body)[:3]


def eigenaxis_error(q_ref_to_body_est: np.ndarray, q_ref_to_body_cmd: np.ndarray):
    """Eigenaxis ``lambda`` (unit, body axes) and angle ``theta`` in [0, pi] [rad] of the
    rotation from the estimated to the commanded attitude, the shorter way round.

    Returns ``(theta * lambda, theta)``.
    """
    qe = quat_product(quat_inverse(q_ref_to_body_est), q_ref_to_body_cmd)
    if qe[3] < 0.0:
        qe = -qe
    s = float(np.linalg.norm(qe[:3]))
    theta = 2.0 * np.arctan2(s, qe[3])
    if s < 1e-300:
        return np.zeros(3), 0.0
    return qe[:3] / s * theta, float(theta)
