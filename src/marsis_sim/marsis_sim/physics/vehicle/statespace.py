"""State-space model of the flexible vehicle (paper eqs. 20-26), and its closed loops with the
PD law of eq. 28, with python-control doing the linear analysis.

States ``x = [theta (3), eta (n), omega (3), eta_dot (n), Omega (N)]``: small bus rotation
relative to inertial axes and body rate (body axes), boom modal coordinates and rates, wheel
speeds relative to the bus. Inputs ``[u (N) wheel motor torques, tau (3) external bus torque]``.
Outputs ``[theta (3), omega (3), Omega (N), tip deflections (3 per boom, body axes)]``.

With ``M = [[J_eff, L^T], [L, M_ee]]`` (see :mod:`.dynamics`) and a stored wheel momentum
``h0`` (relative, default 0) whose gyroscopic coupling ``G(H^w) = -[A h0]x`` acts on the rates:

    M [omega'; eta''] + [G omega; 2 zeta Lambda eta'] + [0; Lambda^2 eta] = [-A u + tau; 0]
    Omega' = u / J_s - A^T omega'

The orbit is left out, as in the paper's linear model (its rate and gravity gradient are
1e-6 of the structural stiffness); the nonlinear plant carries both.
"""
from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np

from ..frames import skew
from .dynamics import FlexibleSpacecraft
from .model import Vehicle


@dataclass
class LinearModel:
    sys: control.StateSpace
    n_modes: int
    n_wheels: int

    @property
    def state_names(self) -> list[str]:
        return list(self.sys.state_labels)


def state_space(v: Vehicle, damping_ratio: float | None = None,
                wheel_bias_nms: np.ndarray | None = None) -> LinearModel:
    """The linear model as a python-control ``StateSpace`` (named signals)."""
    sc = FlexibleSpacecraft(v, damping_ratio)
    n, N = sc.n, sc.N
    A_w, Js = sc.A, sc.Js
    Mq = np.block([[sc.J_eff, sc.L.T], [sc.L, sc.M_ee]])
    Minv = np.linalg.inv(Mq)
    h0 = np.zeros(N) if wheel_bias_nms is None else np.asarray(wheel_bias_nms, float)
    Gy = -skew(A_w @ h0)
    Kq = np.zeros((3 + n, 3 + n))
    Kq[3:, 3:] = np.diag(sc.K_diag)
    Dq = np.zeros((3 + n, 3 + n))
    Dq[:3, :3] = Gy
    Dq[3:, 3:] = np.diag(sc.C_diag)
    Bq = np.zeros((3 + n, N + 3))
    Bq[:3, :N] = -A_w
    Bq[:3, N:] = np.eye(3)
    nq = 3 + n
    nx = 2 * nq + N
    A = np.zeros((nx, nx))
    A[:nq, nq:2 * nq] = np.eye(nq)
    A[nq:2 * nq, :nq] = -Minv @ Kq
    A[nq:2 * nq, nq:2 * nq] = -Minv @ Dq
    B = np.zeros((nx, N + 3))
    B[nq:2 * nq] = Minv @ Bq
    # wheel speeds: Omega' = u / Js - A^T omega'
    A[2 * nq:, :] = -A_w.T @ A[nq:nq + 3, :]
    B[2 * nq:, :] = -A_w.T @ B[nq:nq + 3, :]
    B[2 * nq:, :N] += np.eye(N) / Js
    nb = len(v.blocks)
    C = np.zeros((6 + N + 3 * nb, nx))
    C[0:3, 0:3] = np.eye(3)
    C[3:6, nq:nq + 3] = np.eye(3)
    C[6:6 + N, 2 * nq:] = np.eye(N)
    for i, blk in enumerate(v.blocks):
        cols = slice(3 + blk.index.start, 3 + blk.index.stop)
        C[6 + N + 3 * i:9 + N + 3 * i, cols] = blk.mount.C_boom_to_body @ blk.tip_shape
    D = np.zeros((C.shape[0], N + 3))
    axes = "xyz"
    states = ([f"theta_{a}" for a in axes] + [f"eta{i}" for i in range(n)]
              + [f"omega_{a}" for a in axes] + [f"eta_dot{i}" for i in range(n)]
              + [f"wheel{i}_speed" for i in range(N)])
    inputs = [f"u_wheel{i}" for i in range(N)] + [f"tau_ext_{a}" for a in axes]
    outputs = ([f"theta_{a}" for a in axes] + [f"omega_{a}" for a in axes]
               + [f"wheel{i}_speed" for i in range(N)]
               + [f"tip_{blk.mount.name}_{a}" for blk in v.blocks for a in axes])
    sys = control.ss(A, B, C, D, states=states, inputs=inputs, outputs=outputs, name="marsis")
    return LinearModel(sys, n, N)


def pd_gain(lin: LinearModel, kp: np.ndarray, kd: np.ndarray, axes_body: np.ndarray) -> np.ndarray:
    """Static output feedback of eq. 28 at the nominal attitude: the law requests
    ``tau = -Kp theta - Kd omega`` and the wheels deliver it with ``u = -pinv(A) tau``."""
    N = lin.n_wheels
    n_out, n_in = lin.sys.noutputs, lin.sys.ninputs
    K = np.zeros((n_in, n_out))
    P = np.linalg.pinv(axes_body)
    K[:N, 0:3] = P @ np.diag(kp)
    K[:N, 3:6] = P @ np.diag(kd)
    return K


def closed_loop(lin: LinearModel, K: np.ndarray, dt: float | None = None) -> control.StateSpace:
    """The loop closed with ``u = u_ext + K y``: continuous, or sampled with a zero-order
    hold of period ``dt`` (the command of step k computed from the state at t_k, as in the
    lock-step loop)."""
    plant = lin.sys if dt is None else control.c2d(lin.sys, dt, method="zoh")
    return control.feedback(plant, K, sign=+1)


@dataclass(frozen=True)
class Pole:
    frequency_hz: float      # natural frequency |s| / 2 pi
    damping: float

    @property
    def label(self) -> str:
        return f"{self.frequency_hz:.6g} Hz, zeta {self.damping:.4f}"


def poles(sys: control.StateSpace, min_hz: float = 1e-6) -> list[Pole]:
    """Distinct poles (one per complex pair) above ``min_hz``, ascending; a sampled system's
    poles are mapped to continuous time by ``s = ln(z) / dt``."""
    with np.errstate(invalid="ignore", divide="ignore"):     # zero poles: zeta is 0/0
        wn, zeta, _ = control.damp(sys, doprint=False)
    out = {}
    for w, z in zip(np.atleast_1d(wn), np.atleast_1d(zeta)):
        f = float(w) / (2 * np.pi)
        if f > min_hz:
            out[(round(f, 12), round(float(z), 10))] = Pole(f, float(z))
    return sorted(out.values(), key=lambda p: (p.frequency_hz, p.damping))


def export_npz(lin: LinearModel, path) -> None:
    """A, B, C, D and the signal names, for other tools (numpy ``.npz``)."""
    s = lin.sys
    np.savez(path, A=s.A, B=s.B, C=s.C, D=s.D, states=np.array(s.state_labels),
             inputs=np.array(s.input_labels), outputs=np.array(s.output_labels))
