"""Quaternions, direction-cosine matrices and Euler angles of the truth model.

Conventions (the same everywhere in this project):

* Quaternions are Hamilton quaternions stored **scalar last**, ``q = [x, y, z, w]``, as in
  ``geometry_msgs/Quaternion``.
* ``q_a_to_b`` is the rotation that carries frame *a* onto frame *b*. Its rotation matrix
  ``R = dcm(q_a_to_b)`` maps coordinates in *b* to coordinates in *a*: ``v_a = R @ v_b``
  (so ``R.T`` maps *a* to *b*). Composition: ``q_a_to_c = qmul(q_a_to_b, q_b_to_c)``.
* Kinematics: for ``q_n_to_b`` with ``omega`` the rate of *b* relative to *n* in *b* axes,
  ``dq/dt = 0.5 * qmul(q, [omega, 0])``.
* Euler angles of body relative to LVLH use the intrinsic Z-X-Y sequence: pitch about z,
  then roll about the new x, then yaw about the new y (paper axes: roll X, yaw Y, pitch Z).
"""
from __future__ import annotations

import math

import numpy as np

IDENTITY = np.array([0.0, 0.0, 0.0, 1.0])


def qmul(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Hamilton product ``p * q`` of scalar-last quaternions."""
    px, py, pz, pw = p
    qx, qy, qz, qw = q
    return np.array([
        pw * qx + px * qw + py * qz - pz * qy,
        pw * qy - px * qz + py * qw + pz * qx,
        pw * qz + px * qy - py * qx + pz * qw,
        pw * qw - px * qx - py * qy - pz * qz,
    ])


def qconj(q: np.ndarray) -> np.ndarray:
    """Conjugate (inverse of a unit quaternion)."""
    return np.array([-q[0], -q[1], -q[2], q[3]])


def qnormalize(q: np.ndarray) -> np.ndarray:
    """Unit quaternion with non-negative scalar part (one of the two equivalent signs)."""
    q = np.asarray(q, dtype=float)
    n = np.linalg.norm(q)
    if not np.isfinite(n) or n == 0.0:
        raise ValueError(f"quaternion {q} cannot be normalised")
    q = q / n
    return -q if q[3] < 0.0 else q


def dcm(q: np.ndarray) -> np.ndarray:
    """Rotation matrix R of ``q_a_to_b`` with ``v_a = R @ v_b``."""
    x, y, z, w = q
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def from_dcm(R: np.ndarray) -> np.ndarray:
    """Inverse of :func:`dcm` (Shepperd's method), scalar part non-negative."""
    R = np.asarray(R, dtype=float)
    tr = np.trace(R)
    cands = np.array([tr, R[0, 0], R[1, 1], R[2, 2]])
    i = int(np.argmax(cands))
    if i == 0:
        w = 0.5 * np.sqrt(1.0 + tr)
        q = np.array([(R[2, 1] - R[1, 2]) / (4 * w), (R[0, 2] - R[2, 0]) / (4 * w),
                      (R[1, 0] - R[0, 1]) / (4 * w), w])
    elif i == 1:
        x = 0.5 * np.sqrt(1.0 + 2 * R[0, 0] - tr)
        q = np.array([x, (R[0, 1] + R[1, 0]) / (4 * x), (R[0, 2] + R[2, 0]) / (4 * x),
                      (R[2, 1] - R[1, 2]) / (4 * x)])
    elif i == 2:
        y = 0.5 * np.sqrt(1.0 + 2 * R[1, 1] - tr)
        q = np.array([(R[0, 1] + R[1, 0]) / (4 * y), y, (R[1, 2] + R[2, 1]) / (4 * y),
                      (R[0, 2] - R[2, 0]) / (4 * y)])
    else:
        z = 0.5 * np.sqrt(1.0 + 2 * R[2, 2] - tr)
        q = np.array([(R[0, 2] + R[2, 0]) / (4 * z), (R[1, 2] + R[2, 1]) / (4 * z), z,
                      (R[1, 0] - R[0, 1]) / (4 * z)])
    return qnormalize(q)


def axis_angle(axis: np.ndarray, angle_rad: float) -> np.ndarray:
    """Quaternion of a right-handed rotation by ``angle_rad`` about the unit ``axis``."""
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    return np.concatenate([a * np.sin(0.5 * angle_rad), [np.cos(0.5 * angle_rad)]])


def euler_zxy(q_lvlh_to_body) -> tuple[float, float, float]:
    """(roll, pitch, yaw) [rad] of the intrinsic Z-X-Y sequence (pitch, then roll, then yaw).

    ``R = Rz(pitch) @ Rx(roll) @ Ry(yaw)`` is the matrix of ``q_lvlh_to_body``; the entries
    of :func:`dcm` it needs are formed in Python floats (the plant calls this every step).
    """
    x, y, z, w = q_lvlh_to_body
    roll = math.asin(min(max(2 * (y * z + x * w), -1.0), 1.0))                 # R[2, 1]
    pitch = math.atan2(-2 * (x * y - z * w), 1 - 2 * (x * x + z * z))         # -R[0, 1], R[1, 1]
    yaw = math.atan2(-2 * (x * z - y * w), 1 - 2 * (x * x + y * y))           # -R[2, 0], R[2, 2]
    return roll, pitch, yaw


def from_euler_zxy(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """Quaternion of ``Rz(pitch) @ Rx(roll) @ Ry(yaw)``; inverse of :func:`euler_zxy`."""
    return qnormalize(qmul(qmul(axis_angle([0, 0, 1], pitch), axis_angle([1, 0, 0], roll)),
                           axis_angle([0, 1, 0], yaw)))


def cross3(a, b) -> np.ndarray:
    """Cross product of two 3-vectors (``np.cross`` costs ~50 us per call on small arrays)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def skew(v) -> np.ndarray:
    """``[v]x`` with ``skew(a) @ b == cross(a, b)``."""
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def unskew(S: np.ndarray) -> np.ndarray:
    """The vector of a skew-symmetric matrix: ``unskew(skew(v)) == v``."""
    return np.array([S[2, 1], S[0, 2], S[1, 0]])
