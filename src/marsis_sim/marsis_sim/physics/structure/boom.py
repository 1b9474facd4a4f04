"""A MARSIS boom as a serial chain of hinged Bernoulli-Euler segments (paper eqs. 9-15).

Each of the ``n_segments`` segments is a uniform beam mesh with its own nodes; the fold-hinge
hardware at each splice may carry a lumped mass. Segment i's
last node and segment i+1's first node are joined by an ideal spherical joint (equal
translations) carrying a rotational spring about each axis (torsion about x, bending about y
and z). The first node of segment 1 is joined to the base (the bus, fixed here) by a
spherical joint with the root springs. Boom axes: x along the boom from root to tip, y and z
transverse; ``k_about_y`` resists rotation about y (deflection along z), ``k_about_z``
rotation about z (deflection along y).

Two independent formulations give the same model:

* :func:`constrained_model` - the paper's: block-diagonal unconstrained ``M_t``, ``K_t`` of all
  segments (springs included, eq. 12), the constraint Jacobian ``Phi`` of the joints
  (``Phi_ri = -1``, ``Phi_rj = +1``), and the reduced ``M_r = P2^T M_t P2``, ``K_r = P2^T K_t P2``
  with ``P2`` the null space of ``Phi`` from its SVD (eqs. 13-15).
* :func:`direct_model` - a classical assembly in which the joint nodes share their three
  translational degrees of freedom (sparse matrices).
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from functools import lru_cache
from typing import Mapping

import numpy as np

from ...params import ParameterError, require
from .beam import NDOF, Section, element_matrices


@dataclass(frozen=True)
class Springs:
    """Rotational springs [N m/rad] about the boom's x (torsion), y and z axes."""

    about_x: float
    about_y: float
    about_z: float

    def array(self) -> np.ndarray:
        return np.array([self.about_x, self.about_y, self.about_z])


MASS_MODELS = ("consistent", "lumped")


def _mass_model(p: Mapping, field: str) -> str:
    v = require(p, field, kind=str, default="consistent")
    if v not in MASS_MODELS:
        raise ParameterError(f"parameter '{field}' = {v!r}: allowed {MASS_MODELS}")
    return v


@dataclass(frozen=True)
class BoomParams:
    name: str
    length_m: float
    n_segments: int
    elements_per_segment: int
    section: Section
    root: Springs
    hinge: Springs
    tip_mass_kg: float = 0.0
    hinge_mass_kg: float = 0.0     # lumped fold-hinge hardware at each of the n_segments-1 splices

    @property
    def mass_kg(self) -> float:
        return (self.section.mass_per_length_kg_m * self.length_m + self.tip_mass_kg
                + self.hinge_mass_kg * (self.n_segments - 1))

    @classmethod
    def from_dict(cls, p: Mapping, name: str) -> "BoomParams":
        """Read ``booms.<name>`` (see ros_ws/config/booms.yaml for the fields and sources)."""
        b = f"booms.{name}"
        sec = Section.tube_from_stiffness(
            require(p, f"{b}.EI_nm2", 1e-2, 1e7), require(p, f"{b}.tube_mean_radius_m", 1e-3, 0.5),
            require(p, f"{b}.shear_to_youngs_ratio", 0.01, 1.0),
            require(p, f"{b}.mass_per_length_kg_m", 1e-3, 10.0),
            require(p, f"{b}.rotary_inertia", kind=bool, default=True),
            require(p, f"{b}.EI_z_over_EI_y", 0.1, 10.0, default=1.0),
            _mass_model(p, f"{b}.mass_model") == "lumped")
        ratio = require(p, f"{b}.hinge.z_over_y_ratio", 0.01, 100.0)
        ky = require(p, f"{b}.hinge.k_about_y_nm_per_rad", 1e-3, 1e9)
        springs = lambda pre, kyy, kzz: Springs(require(p, f"{pre}.k_about_x_nm_per_rad", 1e-3, 1e9), kyy, kzz)  # noqa: E731
        nseg = require(p, f"{b}.n_segments", 1, 1000, kind=int)
        return cls(name, require(p, f"{b}.length_m", 0.01, 1000.0), nseg,
                   require(p, f"{b}.elements_per_segment", 1, 1000, kind=int), sec,
                   springs(f"{b}.root", require(p, f"{b}.root.k_about_y_nm_per_rad", 1e-3, 1e9),
                           require(p, f"{b}.root.k_about_z_nm_per_rad", 1e-3, 1e9)),
                   springs(f"{b}.hinge", ky, ratio * ky),
                   require(p, f"{b}.tip_mass_kg", 0.0, 100.0, default=0.0),
                   require(p, f"{b}.hinge.mass_kg", 0.0, 10.0, default=0.0))


@dataclass
class ConstrainedModel:
    """The paper's formulation. ``P2`` (n_t x n_r) maps reduced to segment coordinates."""

    M_t: np.ndarray
    K_t: np.ndarray
    Phi: np.ndarray
    P1: np.ndarray
    P2: np.ndarray
    M_r: np.ndarray
    K_r: np.ndarray
    node_x_m: np.ndarray       # position along the boom of every segment node (n_t / 6)


def _segment_layout(p: BoomParams):
    ne = p.elements_per_segment
    le = p.length_m / p.n_segments / ne
    nodes_per_seg = ne + 1
    x = np.concatenate([i * p.length_m / p.n_segments + le * np.arange(nodes_per_seg)
                        for i in range(p.n_segments)])
    return ne, le, nodes_per_seg, x


def _add_spring(K: np.ndarray, i_rot: int, j_rot: int | None, k: np.ndarray) -> None:
    """Rotational springs between the rotation dofs starting at i_rot and j_rot (None: ground)."""
    for a in range(3):
        K[i_rot + a, i_rot + a] += k[a]
        if j_rot is not None:
            K[j_rot + a, j_rot + a] += k[a]
            K[i_rot + a, j_rot + a] -= k[a]
            K[j_rot + a, i_rot + a] -= k[a]


def constrained_model(p: BoomParams, root: str = "spring") -> ConstrainedModel:
    """Unconstrained segments + joint constraints, reduced by the SVD null space.

    ``root``: ``"spring"`` (spherical joint with root springs), ``"clamped"`` (all six root
    dofs fixed) or ``"free"`` (nothing at the root: a free-free chain). The root springs act
    on the root's three rotations alone, so the reduced stiffness is the chain's own plus
    ``R^T diag(k_root) R`` with ``R`` the rows of ``P2`` of those rotations: the rest does not
    depend on them and is computed once per chain (a campaign that disperses the springs pays
    only for its eigen-solution)."""
    if root not in ("spring", "clamped", "free"):
        raise ValueError(f"root must be 'spring', 'clamped' or 'free', got {root!r}")
    M_t, K_t0, Phi, P1, P2, M_r, K_r0, x = _chain(springless(p), root)
    if root != "spring":
        return ConstrainedModel(M_t, K_t0, Phi, P1, P2, M_r, K_r0, x)
    k = p.root.array()
    K_t = K_t0.copy()
    _add_spring(K_t, 3, None, k)
    R = P2[3:6, :]
    return ConstrainedModel(M_t, K_t, Phi, P1, P2, M_r, K_r0 + R.T @ (k[:, None] * R), x)


@lru_cache(maxsize=16)
def _chain(p: BoomParams, root: str):
    """The chain without its root springs: M_t, K_t, the constraints, P1, P2, M_r, K_r, the
    node positions (read-only arrays, shared by every caller)."""
    ne, le, nps, x = _segment_layout(p)
    nseg = p.n_segments
    n_t = nseg * nps * NDOF
    M_t = np.zeros((n_t, n_t))
    K_t = np.zeros((n_t, n_t))
    ke, me = element_matrices(le, p.section)
    for s in range(nseg):
        for e in range(ne):
            sl = slice((s * nps + e) * NDOF, (s * nps + e) * NDOF + 12)
            K_t[sl, sl] += ke
            M_t[sl, sl] += me
    rows = []
    for s in range(nseg - 1):            # hinge between segment s (last node) and s+1 (first)
        a = (s * nps + nps - 1) * NDOF
        b = ((s + 1) * nps) * NDOF
        _add_spring(K_t, a + 3, b + 3, p.hinge.array())
        M_t[a:a + 3, a:a + 3] += p.hinge_mass_kg * np.eye(3)   # on one side of the joint
        for d in range(3):
            r = np.zeros(n_t)
            r[a + d], r[b + d] = -1.0, 1.0
            rows.append(r)
    if root in ("spring", "clamped"):
        for d in range(3 if root == "spring" else 6):
            r = np.zeros(n_t)
            r[d] = 1.0
            rows.append(r)
    if p.tip_mass_kg:
        tip = (nseg * nps - 1) * NDOF
        M_t[tip:tip + 3, tip:tip + 3] += p.tip_mass_kg * np.eye(3)
    Phi = np.array(rows) if rows else np.zeros((0, n_t))
    if Phi.shape[0]:
        _, sv, Vt = np.linalg.svd(Phi)
        rank = int(np.sum(sv > sv.max() * 1e-12))
        P1, P2 = Vt[:rank].T, Vt[rank:].T
    else:
        P1, P2 = np.zeros((n_t, 0)), np.eye(n_t)
    out = (M_t, K_t, Phi, P1, np.ascontiguousarray(P2), P2.T @ M_t @ P2, P2.T @ K_t @ P2, x)
    for a in out:
        a.flags.writeable = False
    return out


#: The motions a straight boom's element, joint, spring and mass matrices never couple (by each
#: node's dof: u_x, u_y, u_z, theta_x, theta_y, theta_z): axial, torsion, bending in the x-y plane
#: (u_y, theta_z) and in the x-z plane (u_z, theta_y).
PLANES = {"axial": (0,), "torsion": (3,), "bending_xy": (1, 5), "bending_xz": (2, 4)}


@dataclass(frozen=True)
class Plane:
    """One uncoupled motion of the chain, reduced by the SVD null space of its own joint
    constraints: its dofs in the segment coordinates, ``P2`` (its null space), ``M_r`` and the
    chain's ``K_r`` without the root springs, and ``R`` (the rows of ``P2`` of the root's
    rotations in this plane) with the root axes they turn about."""

    name: str
    dofs: np.ndarray
    P2: np.ndarray
    M_r: np.ndarray
    K_r0: np.ndarray
    R: np.ndarray
    root_axes: tuple


def plane_models(p: BoomParams, root: str = "spring") -> list[Plane]:
    """:func:`constrained_model`, plane by plane: the same reduced model (the paper's SVD
    null-space projection, eqs. 13-15, of each plane's constraints), in four blocks that an
    eigen-solution can take one at a time (a fifteenth of the dense solve's cost). The root
    springs enter each plane's stiffness as in :func:`constrained_model`."""
    if root not in ("spring", "clamped", "free"):
        raise ValueError(f"root must be 'spring', 'clamped' or 'free', got {root!r}")
    planes = springless_planes(p, root)
    if root != "spring":
        return planes
    k = p.root.array()
    return [dataclasses.replace(pl, K_r0=with_root_springs(pl, k[list(pl.root_axes)])) if pl.root_axes
            else pl for pl in planes]


def springless_planes(p: BoomParams, root: str = "spring") -> list["Plane"]:
    """The planes of :func:`plane_models` without the root springs (their stiffness the
    chain's alone: :func:`with_root_springs` adds them), solved once per boom and shared."""
    return _planes(springless(p), root)


def springless(p: BoomParams) -> BoomParams:
    """The boom without its root springs (what the planes' reduction depends on)."""
    return dataclasses.replace(p, root=Springs(0.0, 0.0, 0.0))


def with_root_springs(pl: "Plane", k_axes: np.ndarray) -> np.ndarray:
    """A plane's reduced stiffness with the root springs ``k_axes`` [N m/rad] about its root
    axes (``pl.root_axes``, in that order) added."""
    return pl.K_r0 + pl.R.T @ (np.asarray(k_axes, dtype=float)[:, None] * pl.R)


def chain_mass(p: BoomParams, root: str = "spring") -> tuple[np.ndarray, np.ndarray]:
    """``(M_t, node_x_m)`` of the chain (what the root springs do not change), shared read-only."""
    c = _chain(springless(p), root)
    return c[0], c[7]


@lru_cache(maxsize=16)
def _planes(p: BoomParams, root: str) -> list[Plane]:
    M_t, K_t, Phi = _chain(p, root)[:3]
    n_t = M_t.shape[0]
    out = []
    for name, local in PLANES.items():
        dofs = np.array([n * NDOF + d for n in range(n_t // NDOF) for d in local])
        rest = np.setdiff1d(np.arange(n_t), dofs)
        rows = Phi[:, dofs]
        if Phi.shape[0]:
            rows = rows[np.abs(Phi[:, rest]).max(axis=1) == 0] if rest.size else rows
            rows = rows[np.abs(rows).max(axis=1) > 0]
        if rows.shape[0]:
            _, sv, Vt = np.linalg.svd(rows)
            rank = int(np.sum(sv > sv.max() * 1e-12))
            P2 = np.ascontiguousarray(Vt[rank:].T)
        else:
            P2 = np.eye(dofs.size)
        Mg, Kg = M_t[np.ix_(dofs, dofs)], K_t[np.ix_(dofs, dofs)]
        axes = tuple(d - 3 for d in local if d >= 3)          # the root rotations in this plane
        R = P2[[int(np.nonzero(dofs == 3 + a)[0][0]) for a in axes], :]
        pl = Plane(name, dofs, P2, P2.T @ Mg @ P2, P2.T @ Kg @ P2, R, axes)
        for a in (pl.dofs, pl.P2, pl.M_r, pl.K_r0, pl.R):
            a.flags.writeable = False
        out.append(pl)
    return out


def direct_model(p: BoomParams, root: str = "spring") -> tuple:   # (K, M), scipy.sparse CSR
    """Independent sparse assembly: joint nodes share their translations, each side keeps
    its own rotations; fixed root translations (and rotations if clamped) are removed."""
    import scipy.sparse as sp
    ne, le, nps, _ = _segment_layout(p)
    nseg = p.n_segments
    # dof map: for every segment node, 6 global indices
    idx = np.zeros((nseg, nps, NDOF), dtype=int)
    nxt = 0
    for s in range(nseg):
        for j in range(nps):
            if j == 0 and s > 0:
                idx[s, 0, :3] = idx[s - 1, nps - 1, :3]          # shared translations
                idx[s, 0, 3:] = np.arange(nxt, nxt + 3)
                nxt += 3
            else:
                idx[s, j] = np.arange(nxt, nxt + NDOF)
                nxt += NDOF
    ke, me = element_matrices(le, p.section)
    rows, cols, kv, mv = [], [], [], []
    for s in range(nseg):
        for e in range(ne):
            g = np.concatenate([idx[s, e], idx[s, e + 1]])
            rows.append(np.repeat(g, 12))
            cols.append(np.tile(g, 12))
            kv.append(ke.ravel())
            mv.append(me.ravel())

    def spring(i, j, k):
        for a in range(3):
            if j is None:
                rows.append([i[a]]), cols.append([i[a]]), kv.append([k[a]]), mv.append([0.0])
            else:
                rows.append([i[a], j[a], i[a], j[a]]), cols.append([i[a], j[a], j[a], i[a]])
                kv.append([k[a], k[a], -k[a], -k[a]]), mv.append([0.0] * 4)

    for s in range(nseg - 1):
        spring(idx[s, nps - 1, 3:], idx[s + 1, 0, 3:], p.hinge.array())
        if p.hinge_mass_kg:
            t = idx[s, nps - 1, :3]
            rows.append(t), cols.append(t), kv.append([0.0] * 3), mv.append([p.hinge_mass_kg] * 3)
    if root == "spring":
        spring(idx[0, 0, 3:], None, p.root.array())
    if p.tip_mass_kg:
        t = idx[nseg - 1, nps - 1, :3]
        rows.append(t), cols.append(t), kv.append([0.0] * 3), mv.append([p.tip_mass_kg] * 3)
    r, c = np.concatenate(rows), np.concatenate(cols)
    K = sp.coo_matrix((np.concatenate(kv), (r, c)), shape=(nxt, nxt)).tocsr()
    M = sp.coo_matrix((np.concatenate(mv), (r, c)), shape=(nxt, nxt)).tocsr()
    fixed = {"spring": idx[0, 0, :3], "clamped": idx[0, 0], "free": np.array([], int)}[root]
    keep = np.setdiff1d(np.arange(nxt), fixed)
    return K[keep][:, keep], M[keep][:, keep]


#: Shift [rad^2/s^2] that makes K + SHIFT M positive definite also for free-free models;
#: well below the lowest flexible mode of interest (1 mHz).
SHIFT = (2 * np.pi * 1e-3) ** 2


def low_modes(K: np.ndarray, M: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    """The ``n`` lowest eigenpairs of ``K v = lam M v`` with high *relative* accuracy.

    A boom's spectrum spans ~10 decades (axial modes far above the 0.07 Hz fundamental), and a
    backward-stable solver's error scales with the largest eigenvalue. Solving the inverse
    problem ``M v = mu (K + s M) v`` puts the lowest modes at the top (``mu = 1/(lam + s)``),
    where the error is relative to them.
    """
    import scipy.linalg as sla
    n = min(n, K.shape[0])
    if n <= 0:                              # none asked (the booms held rigid)
        return np.zeros(0), np.zeros((K.shape[0], 0))
    mu, v = sla.eigh(M, K + SHIFT * M, subset_by_index=(K.shape[0] - n, K.shape[0] - 1))
    lam = 1.0 / mu[::-1] - SHIFT
    v = v[:, ::-1]
    v /= np.sqrt(np.einsum("ij,ij->j", v, M @ v))        # mass-normalise
    return lam, v


def frequencies_hz(K, M, n_modes: int = 20, sparse: bool = False) -> np.ndarray:
    """The ``n_modes`` lowest natural frequencies [Hz], ascending (rigid-body modes ~0)."""
    import scipy.sparse as sp
    if sparse:
        from scipy.sparse.linalg import eigsh
        # fixed start vector: ARPACK's default is random, which would make fits unrepeatable
        lam = eigsh(K, k=n_modes, M=M, sigma=-SHIFT, which="LM", return_eigenvectors=False,
                    v0=np.ones(K.shape[0]))
    else:
        K = K.toarray() if sp.issparse(K) else K
        M = M.toarray() if sp.issparse(M) else M
        lam = low_modes(K, M, n_modes)[0]
    return np.sqrt(np.clip(np.sort(lam), 0.0, None)) / (2 * np.pi)


#: Above this many degrees of freedom the sparse direct solution is faster (make bench).
SPARSE_ABOVE_DOFS = 250


def boom_frequencies_hz(p: BoomParams, n_modes: int = 20, root: str = "spring") -> np.ndarray:
    """Lowest frequencies [Hz] of a boom, by the fastest exact route for its mesh size: the
    sparse direct assembly with shift-invert Lanczos for large meshes, dense otherwise."""
    K, M = direct_model(p, root)
    return frequencies_hz(K, M, n_modes, sparse=K.shape[0] > SPARSE_ABOVE_DOFS and root != "free")
