"""An independent, non-modal model of the free vehicle, to check the hybrid model against.

Every boom is the direct finite-element assembly of :func:`structure.boom.direct_model` with a
free root (no springs, all six root-node dofs kept). The vehicle's degrees of freedom are the
bus's translation and rotation about the *bus-frame origin* (not the vehicle's centre of mass,
so that no quantity of the hybrid model is reused), the wheel spin angles, and every boom dof
but the root translations, which follow the bus: ``u_root = C^T (u + theta x r)``. The root
springs join the root node's rotations to the bus rotation ``C^T theta``. No modes, no
participation factors: ``K`` and ``M`` come from element matrices and springs alone.
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import eigsh

from ..frames import skew
from ..structure.boom import SHIFT, direct_model
from .model import VehicleParams


def full_assembly(p: VehicleParams):
    """Sparse ``(K, M)`` of the whole free vehicle; the first 6 + N dofs are bus and wheels."""
    N = p.wheels.count
    Js = p.wheels.spin_inertia_kgm2
    n_bus = 6 + N
    parts = []          # (K_b, M_b, T_b) with q_b = T_b @ q_global
    offset = n_bus
    for mt in p.mounts:
        Kb, Mb = direct_model(p.booms[mt.model], root="free")
        nb = Kb.shape[0]
        n_own = nb - 3
        C = mt.C_boom_to_body
        # root translation in boom axes per unit bus translation and rotation
        G = np.zeros((3, 6))
        for j in range(3):
            e = np.zeros(3)
            e[j] = 1.0
            G[:, j] = C.T @ e
            G[:, 3 + j] = C.T @ np.cross(e, mt.root_bus_m)
        rows, cols, vals = [], [], []
        for a in range(3):
            for j in range(6):
                if G[a, j] != 0.0:
                    rows.append(a), cols.append(j), vals.append(G[a, j])
        for k in range(n_own):
            rows.append(3 + k), cols.append(offset + k), vals.append(1.0)
        parts.append((Kb, Mb, rows, cols, vals, nb, mt, offset))
        offset += n_own
    n = offset
    K = sp.csr_matrix((n, n))
    M = sp.csr_matrix((n, n))
    for Kb, Mb, rows, cols, vals, nb, mt, off in parts:
        T = sp.csr_matrix((vals, (rows, cols)), shape=(nb, n))
        K = K + T.T @ Kb @ T
        M = M + T.T @ Mb @ T
        # root springs: k_a (theta_root,a - (C^T theta)_a)^2 / 2
        k = p.booms[mt.model].root.array()
        S = np.zeros((3, n))
        for a in range(3):
            S[a, off + 0 + a] = 1.0        # root node rotation a: own dof 3 + a -> global off + a
            S[a, 3:6] -= mt.C_boom_to_body[:, a]
        S = sp.csr_matrix(S)
        K = K + S.T @ sp.diags(k) @ S
    # bus (about the bus-frame origin) and wheels
    Mbus = np.zeros((n_bus, n_bus))
    m, c, Jc = p.bus_mass_kg, p.bus_com_bus_m, p.bus_inertia_kgm2
    cx = skew(c)
    Mbus[:3, :3] = m * np.eye(3)
    Mbus[:3, 3:6] = -m * cx
    Mbus[3:6, :3] = m * cx
    Mbus[3:6, 3:6] = Jc + m * (c @ c * np.eye(3) - np.outer(c, c))
    A = p.wheels.axes_body
    Mbus[3:6, 6:] = Js * A
    Mbus[6:, 3:6] = Js * A.T
    Mbus[6:, 6:] = Js * np.eye(N)
    M = M + sp.csr_matrix((Mbus[np.nonzero(Mbus)], np.nonzero(Mbus)), shape=(n, n))
    return K.tocsr(), M.tocsr()


def full_assembly_frequencies_hz(p: VehicleParams, n: int) -> np.ndarray:
    """The ``n`` lowest free-free frequencies [Hz] of :func:`full_assembly`, zeros included.

    Each eigenvalue is the Rayleigh quotient ``x'Kx / x'Mx`` of its shift-invert eigenvector:
    the sparse factorisation of a stiffness spanning eight decades leaves the eigenvalues
    themselves good to ~1e-7 only (8e-8 to 1e-7 between two reference points, by BLAS kernel),
    the quotient's error is the square of the vector's (2e-10, both kernels)."""
    K, M = full_assembly(p)
    _, X = eigsh(K, k=n, M=M, sigma=-SHIFT, which="LM", v0=np.ones(K.shape[0]), tol=1e-14)
    lam = np.einsum("ij,ij->j", X, K @ X) / np.einsum("ij,ij->j", X, M @ X)
    return np.sqrt(np.clip(np.sort(lam), 0.0, None)) / (2 * np.pi)
