"""Nonlinear attitude of the flexible vehicle: large bus rotations, small boom deflections.

State ``x = [q_mci_to_body (4), omega_body_mci_rad_s (3), h_wheel_nms (N), eta (n), eta_dot (n)]``
with ``h_i = J_s (a_i . omega + Omega_i)`` each wheel's absolute axial momentum (as in the rigid
model) and ``eta`` the boom modal coordinates of :class:`~.model.Vehicle` (translation of the
bus eliminated by momentum conservation). With ``J_eff = J - J_s A A^T`` (``J``: the undeformed
vehicle's inertia about its centre of mass, wheels locked), ``L`` the modes' participation on
the bus rotation and ``M_ee`` the modal mass:

    H = J_eff omega + A h + L^T eta_dot                       (total angular momentum, body)
    [J_eff  L^T ] [omega']   [-omega x H - A u + tau_ext]
    [L      M_ee] [eta''  ] = [-2 zeta Lambda eta' - Lambda^2 eta]
    h' = u,   q' = 0.5 q * [omega, 0]

This is Lagrange's equations in quasi-coordinates for a kinetic energy that is frozen at the
undeformed configuration (the small-deflection hybrid-coordinate model); without damping,
control and external torque it conserves ``H`` in inertial axes and the energy
``1/2 omega^T J_eff omega + sum h^2 / (2 J_s) + omega^T L^T eta' + 1/2 eta'^T M_ee eta' +
1/2 eta^T Lambda^2 eta`` exactly. Neglected: centrifugal stiffening (order
``omega^2 / Lambda^2``, 1e-5 at orbit rate) and gravity-gradient forces on the modes.

Integration: the boom modes reach 98 Hz, far above any control period, so the linear part
(``omega``, ``eta``, ``eta'`` under a torque) is propagated exactly by its matrix exponential
and the rest (gyroscopic torque, gravity gradient, quaternion, wheels) by the fourth-order
exponential Runge-Kutta method of Cox and Matthews (ETDRK4, J. Comput. Phys. 176, 2002). With
no nonlinear term it is exact for any step; for the quaternion and wheels it is RK4.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np
import scipy.linalg as sla

from ..frames import cross3, dcm, qmul, qnormalize
from ..spacecraft import WheelLimitReport, limit_wheel_torque
from .model import Vehicle


def phi_times(F: np.ndarray, G: np.ndarray, orders: int = 3) -> tuple[np.ndarray, list[np.ndarray]]:
    """``e^F`` and ``[phi_1(F) G, ..., phi_orders(F) G]`` from one augmented exponential
    (``phi_k(z) = sum_j z^j / (j + k)!``; Saad 1992, Sidje's Expokit)."""
    m, p = F.shape[0], G.shape[1]
    size = m + orders * p
    W = np.zeros((size, size))
    W[:m, :m] = F
    W[:m, m:m + p] = G
    for k in range(1, orders):
        W[m + (k - 1) * p:m + k * p, m + k * p:m + (k + 1) * p] = np.eye(p)
    X = sla.expm(W)
    return X[:m, :m], [X[:m, m + k * p:m + (k + 1) * p] for k in range(orders)]


@dataclass
class EtdStep:
    """Precomputed ETDRK4 matrices for one step length ``h`` [s]."""

    h: float
    E2: np.ndarray           # e^{F h / 2}
    EE: np.ndarray           # [e^{F h / 2}; e^{F h}]: one product for both
    Q: np.ndarray            # (h/2) phi1(F h/2) G
    P: np.ndarray            # h [phi1 - 3 phi2 + 4 phi3, 2 (phi2 - 2 phi3), 4 phi3 - phi2](F h) G


@dataclass
class FlexibleSpacecraft:
    """Equations of motion of the flexible vehicle; see the module docstring."""

    vehicle: Vehicle
    damping_ratio: float | None = None
    _steps: dict = field(default_factory=dict, init=False, repr=False)

    def __post_init__(self):
        v = self.vehicle
        w = v.params.wheels
        self.A = w.axes_body
        self.Js = w.spin_inertia_kgm2
        self.N = w.count
        self.n = v.n_modes
        zeta = v.params.damping_ratio if self.damping_ratio is None else self.damping_ratio
        self.zeta = float(zeta)
        self.J = v.inertia_kgm2
        self.J_eff = self.J - self.Js * (self.A @ self.A.T)
        self.L = v.rotation_participation              # n x 3
        self.M_ee = v.modal_mass
        lam = v.omega_rad_s
        self.K_diag = lam**2
        self.C_diag = 2 * self.zeta * lam
        Mq = np.block([[self.J_eff, self.L.T], [self.L, self.M_ee]])
        Minv = np.linalg.inv(Mq)
        n = self.n
        W_wt, W_we = Minv[:3, :3], Minv[:3, 3:]
        W_et, W_ee = Minv[3:, :3], Minv[3:, 3:]
        m = 3 + 2 * n
        F = np.zeros((m, m))               # z = [omega, eta, eta_dot]
        F[0:3, 3:3 + n] = -W_we * self.K_diag
        F[0:3, 3 + n:] = -W_we * self.C_diag
        F[3:3 + n, 3 + n:] = np.eye(n)
        F[3 + n:, 3:3 + n] = -W_ee * self.K_diag
        F[3 + n:, 3 + n:] = -W_ee * self.C_diag
        G = np.zeros((m, 3))
        G[0:3] = W_wt
        G[3 + n:] = W_et
        self.F, self.G, self.m = F, G, m
        self.Hz = np.zeros((3, m))            # J_eff omega + L^T eta_dot = Hz @ z
        self.Hz[:, 0:3] = self.J_eff
        self.Hz[:, 3 + n:] = self.L.T

    # ---- layout ---------------------------------------------------------------------------
    @property
    def n_wheels(self) -> int:
        return self.N

    def split(self, x: np.ndarray):
        N, n = self.N, self.n
        return x[0:4], x[4:7], x[7:7 + N], x[7 + N:7 + N + n], x[7 + N + n:]

    def initial_state(self, q_mci_to_body, omega_body_mci_rad_s, wheel_speed_rad_s=None,
                      eta=None, eta_dot=None) -> np.ndarray:
        om = np.asarray(omega_body_mci_rad_s, dtype=float)
        rel = np.zeros(self.N) if wheel_speed_rad_s is None else np.asarray(wheel_speed_rad_s, float)
        h = self.Js * (self.A.T @ om + rel)
        z = np.zeros(self.n)
        return np.concatenate([qnormalize(q_mci_to_body), om, h,
                               z if eta is None else np.asarray(eta, float),
                               z if eta_dot is None else np.asarray(eta_dot, float)])

    # ---- physics --------------------------------------------------------------------------
    def angular_momentum_body(self, x: np.ndarray) -> np.ndarray:
        _, om, h, _, ed = self.split(x)
        return self.J_eff @ om + self.A @ h + self.L.T @ ed

    def angular_momentum_mci(self, x: np.ndarray) -> np.ndarray:
        return dcm(x[0:4]) @ self.angular_momentum_body(x)

    def energy(self, x: np.ndarray) -> float:
        """Kinetic energy of bus, wheels and booms plus the booms' strain energy [J]."""
        _, om, h, e, ed = self.split(x)
        return float(0.5 * om @ self.J_eff @ om + 0.5 * np.sum(h**2) / self.Js
                     + om @ (self.L.T @ ed) + 0.5 * ed @ self.M_ee @ ed
                     + 0.5 * np.sum(self.K_diag * e**2))

    def wheel_speed_rad_s(self, x: np.ndarray) -> np.ndarray:
        _, om, h, _, _ = self.split(x)
        return h / self.Js - self.A.T @ om

    def wheel_momentum_rel_nms(self, x: np.ndarray) -> np.ndarray:
        return self.Js * self.wheel_speed_rad_s(x)

    def apply_wheel_limits(self, x: np.ndarray, u_request_nm: np.ndarray, dt: float) -> WheelLimitReport:
        return limit_wheel_torque(self.vehicle.params.wheels, self.wheel_momentum_rel_nms(x),
                                  u_request_nm, dt)

    def derivatives(self, x: np.ndarray, u: np.ndarray, tau_ext: np.ndarray) -> np.ndarray:
        """The right-hand side, for reference integrators and tests (the plant uses ETDRK4)."""
        q, om, _, e, ed = self.split(x)
        f = -cross3(om, self.angular_momentum_body(x)) - self.A @ u + tau_ext
        z = np.concatenate([om, e, ed])
        zd = self.F @ z + self.G @ f
        qd = 0.5 * qmul(q, np.array([om[0], om[1], om[2], 0.0]))
        return np.concatenate([qd, zd[0:3], u, zd[3:]])

    # ---- exponential integrator -----------------------------------------------------------
    def etd(self, h: float) -> EtdStep:
        s = self._steps.get(h)
        if s is None:
            E, (p1, p2, p3) = phi_times(self.F * h, self.G)
            E2, (q1,) = phi_times(self.F * (h / 2), self.G, 1)
            P = h * np.hstack([p1 - 3 * p2 + 4 * p3, 2 * (p2 - 2 * p3), 4 * p3 - p2])
            s = EtdStep(h, E2, np.vstack([E2, E]), (h / 2) * q1, P)
            self._steps = {h: s}
        return s

    def step(self, x: np.ndarray, t: float, h: float, u: np.ndarray,
             tau_ext: Callable[[float, np.ndarray], np.ndarray]) -> np.ndarray:
        """One ETDRK4 step of ``h`` [s] with the motor torques ``u`` held; ``tau_ext(t, q)`` is
        the external torque on the bus [N m, body], re-evaluated at each stage's time.

        Written for speed (small vectors as Python floats, stacked products): the plant runs
        it once per control period."""
        s = self.etd(h)
        N = self.N
        q = x[0:4]
        hw = x[7:7 + N]
        z = np.concatenate((x[4:7], x[7 + N:]))
        Au = self.A @ u
        Ah0 = self.A @ hw
        Hz = self.Hz
        ez = s.EE @ z                           # [e^{Fh/2} z; e^{Fh} z]
        Ez2, Ez = ez[:self.m], ez[self.m:]

        def torque(zs, hfrac, ts, qs):
            H = Hz @ zs + Ah0 + (hfrac * h) * Au
            w0, w1, w2 = zs[0], zs[1], zs[2]
            g = np.array((w2 * H[1] - w1 * H[2], w0 * H[2] - w2 * H[0], w1 * H[0] - w0 * H[1]))
            return g - Au + tau_ext(ts, qs)

        def qdot(qs, zs):
            x_, y_, z_, w_ = qs
            a, b, c = 0.5 * zs[0], 0.5 * zs[1], 0.5 * zs[2]
            return (w_ * a + y_ * c - z_ * b, w_ * b - x_ * c + z_ * a,
                    w_ * c + x_ * b - y_ * a, -x_ * a - y_ * b - z_ * c)

        def qadd(qs, c, d):
            return (qs[0] + c * d[0], qs[1] + c * d[1], qs[2] + c * d[2], qs[3] + c * d[3])

        f1 = torque(z, 0.0, t, q)
        d1 = qdot(q, z)
        za = Ez2 + s.Q @ f1
        qa = qadd(q, 0.5 * h, d1)
        fa = torque(za, 0.5, t + 0.5 * h, qa)
        da = qdot(qa, za)
        zb = Ez2 + s.Q @ fa
        qb = qadd(q, 0.5 * h, da)
        fb = torque(zb, 0.5, t + 0.5 * h, qb)
        db = qdot(qb, zb)
        zc = s.E2 @ za + s.Q @ (2.0 * fb - f1)
        qc = qadd(q, h, db)
        fc = torque(zc, 1.0, t + h, qc)
        dc = qdot(qc, zc)
        zn = Ez + s.P @ np.concatenate((f1, fa + fb, fc))
        k = h / 6.0
        qn = np.array([q[i] + k * (d1[i] + 2.0 * (da[i] + db[i]) + dc[i]) for i in range(4)])
        qn /= np.sqrt(qn @ qn)
        out = np.empty_like(x)
        out[0:4] = qn
        out[4:7] = zn[0:3]
        out[7:7 + N] = hw + h * u
        out[7 + N:] = zn[3:]
        return out
