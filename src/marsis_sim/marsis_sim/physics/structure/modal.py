"""Modal analysis of a boom about its root: frequencies, mass-normalised shapes, effective
modal masses and participation factors (for the hybrid-coordinate coupling to the bus).

With the base (bus) moving rigidly by ``r`` (3 translations of the root point and 3 rotations
about it, boom axes) and the boom deflecting by ``q`` relative to it, the physical motion is
``D r + phi eta``. Then ``L = phi^T M D`` (modes x 6) are the participation factors (the
paper's coupling term ``phi^T M_er``), ``L**2`` the effective modal masses and inertias, and
``D^T M D`` the rigid mass properties of the boom about the root.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from .beam import NDOF
from .boom import (BoomParams, chain_mass, constrained_model, low_modes, springless,
                   springless_planes, with_root_springs)

DIRECTIONS = ("x", "y", "z", "rx", "ry", "rz")
KINDS = ("axial", "bending_y", "bending_z", "torsion")


@dataclass
class Modes:
    frequencies_hz: np.ndarray      # ascending
    shapes: np.ndarray              # n_t x n_modes, mass-normalised: shapes^T M_t shapes = I
    participation: np.ndarray       # n_modes x 6 (x, y, z [sqrt(kg)], rx, ry, rz [sqrt(kg) m])
    effective_mass: np.ndarray      # participation**2: kg for x,y,z; kg m^2 for rotations
    rigid_mass: np.ndarray          # 6 x 6, D^T M D about the root
    kind: list[str]                 # dominant motion of each mode (see KINDS)
    node_x_m: np.ndarray = field(default_factory=lambda: np.zeros(0))   # each node's place on the span

    @property
    def effective_mass_fraction(self) -> np.ndarray:
        return self.effective_mass / np.diag(self.rigid_mass)


def rigid_body_field(node_x_m: np.ndarray) -> np.ndarray:
    """n_t x 6: nodal displacements for unit root translations and rotations (boom axes): a
    rotation e_j about the root moves the node at (x, 0, 0) by e_j x (x, 0, 0) and turns it by e_j."""
    x = np.asarray(node_x_m, dtype=float)
    n = x.size
    D = np.zeros((n, NDOF, 6))
    D[:, 0, 0] = D[:, 1, 1] = D[:, 2, 2] = 1.0
    D[:, 2, 4] = -x                 # e_y x (x, 0, 0) = (0, 0, -x)
    D[:, 1, 5] = x                  # e_z x (x, 0, 0) = (0, x, 0)
    D[:, 3, 3] = D[:, 4, 4] = D[:, 5, 5] = 1.0
    return D.reshape(n * NDOF, 6)


def classify(shape: np.ndarray, M_t: np.ndarray | None, M_shape: np.ndarray | None = None) -> str:
    """Dominant motion of a mode, by its share of modal mass in each kind of dof
    (``M_shape``: ``M_t @ shape``, when the caller has it)."""
    e = shape * (M_t @ shape if M_shape is None else M_shape)
    dof = np.arange(shape.size) % NDOF
    share = [e[dof == 0].sum(), e[(dof == 1) | (dof == 5)].sum(), e[(dof == 2) | (dof == 4)].sum(),
             e[dof == 3].sum()]
    return KINDS[int(np.argmax(share))]


def sign_convention(phi: np.ndarray) -> np.ndarray:
    """Each mode shape (column) with the sign that makes its projection on a fixed generic
    vector positive: an eigen-solver returns either sign, and which one can depend on the
    rounding (a BLAS thread count), so without a convention two builds of one boom could
    differ by the sign of a mode (the same physics, other numbers)."""
    c = np.random.default_rng(20261217).standard_normal(phi.shape[0])
    s = np.sign(c @ phi)
    s[s == 0] = 1.0
    return phi * s


def boom_modes(p: BoomParams, n_modes: int = 20, root: str = "spring") -> Modes:
    """The ``n_modes`` lowest modes of a boom on its root joint (the bus held fixed): the
    lowest of each uncoupled plane's (:func:`.boom.plane_models`), merged by frequency (the
    same modes as one eigen-solution of the whole :func:`.boom.constrained_model`, which the
    tests hold it to)."""
    M_t, x = chain_mass(p, root)            # (the whole reduced model is not needed here)
    base = springless(p)
    k = p.root.array()
    lams, cols = [], []
    for i, pl in enumerate(springless_planes(base, root)):
        springs = tuple(float(k[a]) for a in pl.root_axes) if root == "spring" else ()
        lam, phi = _plane_modes(base, root, i, springs, n_modes)
        lams.append(lam)
        cols.append(phi)
    lam_all, phi_all = np.concatenate(lams), np.hstack(cols)
    order = np.argsort(lam_all, kind="stable")[:min(n_modes, lam_all.size)]
    return _modes(M_t, x, lam_all[order], sign_convention(phi_all[:, order]))


@lru_cache(maxsize=64)
def _plane_modes(base: BoomParams, root: str, index: int, springs: tuple, n_modes: int
                 ) -> tuple[np.ndarray, np.ndarray]:
    """One plane's lowest modes (eigenvalues [rad^2/s^2], shapes on the chain's dofs) with the
    root springs ``springs`` about its root axes: solved once per process for each, so that the
    planes a dispersion leaves alone (the axial one, and the torsion when only the bending
    springs are dispersed) are shared between a campaign's cases (read-only arrays)."""
    pl = springless_planes(base, root)[index]
    K = with_root_springs(pl, np.array(springs)) if springs else pl.K_r0
    lam, vr = low_modes(K, pl.M_r, min(n_modes, pl.M_r.shape[0]))
    phi = np.zeros((chain_mass(base, root)[0].shape[0], lam.size))
    phi[pl.dofs] = pl.P2 @ vr
    for a in (lam, phi):
        a.flags.writeable = False
    return lam, phi


def whole_boom_modes(p: BoomParams, n_modes: int = 20, root: str = "spring") -> Modes:
    """:func:`boom_modes` by one eigen-solution of the whole reduced model (the reference)."""
    cm = constrained_model(p, root)
    lam, vr = low_modes(cm.K_r, cm.M_r, min(n_modes, cm.K_r.shape[0]))
    return _modes(cm.M_t, cm.node_x_m, lam, sign_convention(cm.P2 @ vr))


def _modes(M_t: np.ndarray, node_x_m: np.ndarray, lam: np.ndarray, phi: np.ndarray) -> Modes:
    D = rigid_body_field(node_x_m)
    MD = M_t @ D
    L = phi.T @ MD
    f = np.sqrt(np.clip(lam, 0.0, None)) / (2 * np.pi)
    Mphi = M_t @ phi
    return Modes(f, phi, L, L**2, D.T @ MD, [classify(phi[:, i], None, Mphi[:, i]) for i in range(lam.size)],
                 np.asarray(node_x_m, dtype=float))


def fe_mode_coefficients(n_elements: int, root: str = "clamped", n: int = 4,
                         kappa: float = 0.0, tip_mass_ratio: float = 0.0) -> np.ndarray:
    """``lambda_J = sqrt(omega_J)`` of the x-y bending of a uniform Bernoulli-Euler beam with
    L = EI = m = 1, meshed with ``n_elements`` of :func:`beam.element_matrices` (the planar
    dofs u_y, theta_z of the assembled 3-D mesh).

    ``root``: ``"clamped"``, ``"free"`` (the two rigid-body modes dropped) or ``"spring"``
    (pinned, rotational spring ``kappa = k L / EI``); ``tip_mass_ratio = M_tip / (m L)``.
    """
    from .beam import Section, uniform_mesh
    sec = Section(1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 0.0)
    K, M = uniform_mesh(1.0, n_elements, sec)
    planar = np.sort(np.concatenate([np.arange(1, K.shape[0], NDOF), np.arange(5, K.shape[0], NDOF)]))
    K, M = K[np.ix_(planar, planar)], M[np.ix_(planar, planar)]
    M[-2, -2] += tip_mass_ratio
    if root == "clamped":
        keep = np.arange(2, K.shape[0])
    elif root == "spring":
        K[1, 1] += kappa
        keep = np.arange(1, K.shape[0])
    elif root == "free":
        keep = np.arange(K.shape[0])
    else:
        raise ValueError(f"root must be clamped, spring or free, got {root!r}")
    lam = low_modes(K[np.ix_(keep, keep)], M[np.ix_(keep, keep)], n + 2)[0]
    if root == "free":
        lam = lam[2:]
    return np.sqrt(np.sqrt(np.clip(lam[:n], 0.0, None)))
