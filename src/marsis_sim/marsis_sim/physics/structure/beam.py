"""3-D Bernoulli-Euler beam element (12 degrees of freedom) and uniform meshes.

Node degrees of freedom, in the element's axes (x along the beam):
``[u_x, u_y, u_z, theta_x, theta_y, theta_z]`` [m, rad]. Bending in the x-y plane (deflection
u_y, slope theta_z = du_y/dx) uses ``EI_z``; bending in the x-z plane (u_z, theta_y = -du_z/dx)
uses ``EI_y``. Stiffness and consistent mass are the classical cubic-Hermite matrices
(Przemieniecki, *Theory of Matrix Structural Analysis*, 1968), with the rotary-inertia
(Rayleigh) terms of the cross-section and its polar inertia for torsion.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

NDOF = 6  # per node


@dataclass(frozen=True)
class Section:
    """Cross-section properties [SI]. ``rho_*`` are per unit length."""

    EA_n: float                # axial stiffness [N]
    GJ_nm2: float              # torsional stiffness [N m^2]
    EI_y_nm2: float            # bending about y (deflection along z) [N m^2]
    EI_z_nm2: float            # bending about z (deflection along y) [N m^2]
    mass_per_length_kg_m: float
    rho_Ip_kgm: float          # polar mass moment per length (torsion) [kg m]
    rho_I_kgm: float           # transverse rotary inertia per length [kg m]; 0: Bernoulli-Euler
    lumped: bool = False       # lumped (diagonal) mass instead of consistent

    @classmethod
    def tube_from_stiffness(cls, EI_nm2: float, radius_m: float, shear_to_youngs: float,
                            mass_per_length_kg_m: float, rotary_inertia: bool = True,
                            EI_z_over_EI_y: float = 1.0, lumped: bool = False) -> "Section":
        """A thin round tube of mean radius ``radius_m`` given its bending stiffness ``EI``
        (about y): the tube relations ``A/I = 2/r^2`` and ``J = 2 I`` give
        ``EA = 2 EI / r^2`` and ``GJ = 2 (G/E) EI``. Mass per length may include harness."""
        r2 = radius_m**2
        m = mass_per_length_kg_m
        return cls(2 * EI_nm2 / r2, 2 * shear_to_youngs * EI_nm2, EI_nm2, EI_z_over_EI_y * EI_nm2,
                   m, m * r2, m * r2 / 2 if rotary_inertia else 0.0, lumped)


def _bending(L: float, EI: float, m: float, rhoI: float):
    """4x4 stiffness and mass of bending in the x-y plane on (v1, th1, v2, th2)."""
    k = EI / L**3 * np.array([[12, 6 * L, -12, 6 * L],
                              [6 * L, 4 * L * L, -6 * L, 2 * L * L],
                              [-12, -6 * L, 12, -6 * L],
                              [6 * L, 2 * L * L, -6 * L, 4 * L * L]])
    mt = m * L / 420 * np.array([[156, 22 * L, 54, -13 * L],
                                 [22 * L, 4 * L * L, 13 * L, -3 * L * L],
                                 [54, 13 * L, 156, -22 * L],
                                 [-13 * L, -3 * L * L, -22 * L, 4 * L * L]])
    mr = rhoI / (30 * L) * np.array([[36, 3 * L, -36, 3 * L],
                                     [3 * L, 4 * L * L, -3 * L, -L * L],
                                     [-36, -3 * L, 36, -3 * L],
                                     [3 * L, -L * L, -3 * L, 4 * L * L]])
    return k, mt + mr


def lumped_mass(L: float, s: Section) -> np.ndarray:
    """Diagonal (lumped) mass of one element: half its mass, half its polar and transverse
    rotary inertia at each node (the rotary terms keep the mass matrix definite)."""
    m, Ip, Ir = s.mass_per_length_kg_m * L / 2, s.rho_Ip_kgm * L / 2, s.rho_I_kgm * L / 2
    return np.diag([m, m, m, Ip, Ir, Ir] * 2)


def element_matrices(L: float, s: Section) -> tuple[np.ndarray, np.ndarray]:
    """Stiffness and mass (12 x 12) of one element of length ``L`` [m]: consistent mass, or
    lumped when ``s.lumped``."""
    K = np.zeros((12, 12))
    M = np.zeros((12, 12))
    ax = [0, 6]
    K[np.ix_(ax, ax)] += s.EA_n / L * np.array([[1, -1], [-1, 1]])
    M[np.ix_(ax, ax)] += s.mass_per_length_kg_m * L / 6 * np.array([[2, 1], [1, 2]])
    tor = [3, 9]
    K[np.ix_(tor, tor)] += s.GJ_nm2 / L * np.array([[1, -1], [-1, 1]])
    M[np.ix_(tor, tor)] += s.rho_Ip_kgm * L / 6 * np.array([[2, 1], [1, 2]])
    kb, mb = _bending(L, s.EI_z_nm2, s.mass_per_length_kg_m, s.rho_I_kgm)
    xy = [1, 5, 7, 11]                       # (u_y, theta_z): slope = +du_y/dx
    K[np.ix_(xy, xy)] += kb
    M[np.ix_(xy, xy)] += mb
    kb, mb = _bending(L, s.EI_y_nm2, s.mass_per_length_kg_m, s.rho_I_kgm)
    T = np.diag([1.0, -1.0, 1.0, -1.0])      # (u_z, theta_y): slope = -theta_y
    xz = [2, 4, 8, 10]
    K[np.ix_(xz, xz)] += T @ kb @ T
    M[np.ix_(xz, xz)] += T @ mb @ T
    return K, (lumped_mass(L, s) if s.lumped else M)


def uniform_mesh(length_m: float, n_elements: int, s: Section) -> tuple[np.ndarray, np.ndarray]:
    """Assembled K, M of a straight uniform member of ``n_elements`` along x: (n+1)*6 dofs."""
    if n_elements < 1:
        raise ValueError(f"n_elements must be >= 1, got {n_elements}")
    n = (n_elements + 1) * NDOF
    K = np.zeros((n, n))
    M = np.zeros((n, n))
    ke, me = element_matrices(length_m / n_elements, s)
    for e in range(n_elements):
        sl = slice(e * NDOF, e * NDOF + 12)
        K[sl, sl] += ke
        M[sl, sl] += me
    return K, M
