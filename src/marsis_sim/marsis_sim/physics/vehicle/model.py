"""The integrated vehicle in hybrid coordinates (paper eqs. 16-22): a rigid bus with
reaction wheels and three booms, each represented by its fixed-interface modes.

Frames and points (SI units):

* **bus frame**: the axes of the body frame, origin at the bus's geometric centre; the bus
  centre of mass and the boom root points are given in it (``vehicle.bus.com_m``,
  ``vehicle.booms.<name>.root_m``).
* **body frame**: the same axes, origin ``O`` at the centre of mass of the whole undeformed
  vehicle. Every matrix below is about ``O``, in body axes.
* **boom frame** of boom b: x from root to tip, y and z transverse; ``C_b`` (3 x 3, columns =
  boom axes in body axes) carries boom to body coordinates.

Generalised coordinates of the free-free vehicle: ``[u (3), theta (3), psi (N), eta]``: the
translation of ``O`` and small rotation of the bus, the wheels' spin angles relative to the
bus, and the modal coordinates of every boom (mass-normalised fixed-interface modes of
:func:`marsis_sim.physics.structure.modal.boom_modes`: the boom on its root springs with the
bus held). Boom b's root moves rigidly by ``T_b [u; theta]`` (boom axes), with
``T_b = [[C_b^T, -C_b^T [r_b]x], [0, C_b^T]]``, so that its participation factors about the
root ``L_b`` (paper's ``phi^T M_er``) become ``L_b T_b`` about ``O``. Then

    M = [[M_rr,  M_rw,   L^T],       K = diag(0, 0, Lambda^2)
         [M_wr,  J_s 1,  0  ],       D = diag(0, 0, 2 zeta Lambda)
         [L,     0,      1  ]]

with ``M_rr`` the rigid mass of bus and booms about ``O`` and ``M_rw[theta, psi_i] = J_s a_i``
(the bus inertia includes the wheels as locked rotors). This is exact for small deflections
of the linear structure when every boom mode is kept; truncation drops the high modes.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property, lru_cache
from typing import Mapping

import numpy as np

from ...params import DEFAULT_SET, ParameterError, plant_parameters, require, require_vector
from ..frames import skew, unskew
from ..spacecraft import WheelParams, require_inertia
from ..structure.boom import BoomParams
from ..structure.modal import Modes, boom_modes as solve_boom_modes

BOOM_MODELS = ("dipole", "monopole")


def rigid_mass_about(m: float, c: np.ndarray, J_c: np.ndarray) -> np.ndarray:
    """6 x 6 mass matrix of a rigid body (mass ``m``, centre of mass ``c`` relative to the
    reference point, inertia ``J_c`` about its centre of mass) on ``[u, theta]`` of the point."""
    C = skew(c)
    return np.block([[m * np.eye(3), -m * C], [m * C, J_c - m * C @ C]])


@lru_cache(maxsize=32)
def cached_boom_modes(p: BoomParams, n_modes: int) -> Modes:
    """A boom's modes, solved once per parameters in a process (a campaign's cases that do
    not disperse the booms share them; the arrays are read-only)."""
    m = solve_boom_modes(p, n_modes)
    for a in (m.frequencies_hz, m.shapes, m.participation, m.effective_mass, m.rigid_mass):
        a.flags.writeable = False
    return m


@dataclass(frozen=True)
class BoomMount:
    """Where and how a boom is attached: its model (``dipole``/``monopole`` parameters), the
    root point in the bus frame and the boom axes in body axes."""

    name: str
    model: str
    root_bus_m: np.ndarray
    C_boom_to_body: np.ndarray       # columns: boom x (root -> tip), y, z in body axes

    @classmethod
    def from_dict(cls, p: Mapping, name: str) -> "BoomMount":
        b = f"vehicle.booms.{name}"
        model = require(p, f"{b}.model", kind=str)
        if model not in BOOM_MODELS:
            raise ParameterError(f"parameter '{b}.model' = {model!r}: allowed {BOOM_MODELS}")
        x = require_vector(p, f"{b}.axis_body", 3, -1.0, 1.0)
        z = require_vector(p, f"{b}.z_axis_body", 3, -1.0, 1.0)
        for field_, v in (("axis_body", x), ("z_axis_body", z)):
            if abs(np.linalg.norm(v) - 1.0) > 1e-9:
                raise ParameterError(f"parameter '{b}.{field_}' must be a unit vector, got {v}")
        if abs(x @ z) > 1e-9:
            raise ParameterError(f"parameters '{b}.axis_body' and '{b}.z_axis_body' must be "
                                 f"orthogonal, their dot product is {x @ z}")
        return cls(name, model, require_vector(p, f"{b}.root_m", 3, -10.0, 10.0),
                   np.column_stack([x, np.cross(z, x), z]))


@dataclass(frozen=True)
class VehicleParams:
    """Bus, wheels, boom mounts and structural options of the integrated vehicle."""

    set_name: str
    bus_mass_kg: float
    bus_com_bus_m: np.ndarray
    bus_inertia_kgm2: np.ndarray        # about the bus CoM, wheels included as locked rotors
    wheels: WheelParams
    mounts: tuple[BoomMount, ...]
    booms: dict                         # model name -> BoomParams
    modes_per_boom: int
    damping_ratio: float

    @classmethod
    def from_dict(cls, p: Mapping) -> "VehicleParams":
        J = require_inertia(p, "vehicle.bus.inertia_kgm2")
        names = require(p, "vehicle.booms.names", kind=list)
        if not names or not all(isinstance(n, str) for n in names):
            raise ParameterError(f"parameter 'vehicle.booms.names' must list boom names, got {names!r}")
        mounts = tuple(BoomMount.from_dict(p, n) for n in names)
        booms = {m: BoomParams.from_dict(p, m) for m in sorted({mt.model for mt in mounts})}
        return cls(require(p, "vehicle.set", kind=str),
                   require(p, "vehicle.bus.mass_kg", 1e-3, 1e5),
                   require_vector(p, "vehicle.bus.com_m", 3, -10.0, 10.0), J,
                   WheelParams.from_dict(p), mounts, booms,
                   require(p, "vehicle.modes_per_boom", 0, 500, kind=int),
                   require(p, "vehicle.damping_ratio", 0.0, 1.0))


@dataclass
class BoomBlock:
    """One boom's modes carried to the vehicle (rows/cols ``index`` in the modal block)."""

    mount: BoomMount
    modes: Modes
    index: slice
    root_body_m: np.ndarray          # root point relative to O
    T: np.ndarray                    # 6 x 6: [u; theta] of O -> root motion in boom axes
    tip_shape: np.ndarray            # 3 x n_b: tip translation (boom axes) per unit eta


@dataclass
class Vehicle:
    """Hybrid-coordinate model of the vehicle (see the module docstring)."""

    params: VehicleParams
    boom_modes: dict | None = None      # model name -> Modes, to reuse a solution (e.g. in a fit)
    blocks: list = field(init=False)

    def __post_init__(self):
        p = self.params
        modes = self.boom_modes or {n: cached_boom_modes(b, p.modes_per_boom) for n, b in p.booms.items()}
        self.boom_modes = modes
        # vehicle centre of mass in the bus frame, from the bus and each boom's rigid mass
        m_tot = p.bus_mass_kg
        s = p.bus_mass_kg * p.bus_com_bus_m
        for mt in p.mounts:
            R = modes[mt.model].rigid_mass
            m_b, c_b = R[0, 0], unskew(R[3:6, 0:3]) / R[0, 0]
            m_tot += m_b
            s = s + m_b * (mt.root_bus_m + mt.C_boom_to_body @ c_b)
        self.mass_kg = float(m_tot)
        self.com_bus_m = s / m_tot
        self.blocks = []
        i = 0
        for mt in p.mounts:
            md = modes[mt.model]
            n = md.frequencies_hz.size
            r = mt.root_bus_m - self.com_bus_m
            Ct = mt.C_boom_to_body.T
            T = np.block([[Ct, -Ct @ skew(r)], [np.zeros((3, 3)), Ct]])
            tip = md.shapes.shape[0] - 6
            self.blocks.append(BoomBlock(mt, md, slice(i, i + n), r, T, md.shapes[tip:tip + 3, :]))
            i += n
        self.n_modes = i

    # ---- structural matrices --------------------------------------------------------------
    @cached_property
    def omega_rad_s(self) -> np.ndarray:
        """Fixed-interface modal frequencies of all booms, in modal-block order [rad/s]."""
        return np.concatenate([2 * np.pi * b.modes.frequencies_hz for b in self.blocks])

    @cached_property
    def rigid_mass(self) -> np.ndarray:
        """6 x 6 rigid mass of the undeformed vehicle (bus + booms, wheels locked) about O."""
        p = self.params
        M = rigid_mass_about(p.bus_mass_kg, p.bus_com_bus_m - self.com_bus_m, p.bus_inertia_kgm2)
        for b in self.blocks:
            M = M + b.T.T @ b.modes.rigid_mass @ b.T
        return M

    @property
    def inertia_kgm2(self) -> np.ndarray:
        """Inertia of the undeformed vehicle about its centre of mass (wheels locked)."""
        return self.rigid_mass[3:6, 3:6]

    @cached_property
    def participation(self) -> np.ndarray:
        """n_modes x 6: modal participation on ``[u, theta]`` of O, body axes."""
        L = np.zeros((self.n_modes, 6))
        for b in self.blocks:
            L[b.index] = b.modes.participation @ b.T
        return L

    @property
    def wheel_axes(self) -> np.ndarray:
        return self.params.wheels.axes_body

    @property
    def spin_inertia(self) -> float:
        return self.params.wheels.spin_inertia_kgm2

    def free_free_matrices(self, damping_ratio: float | None = None):
        """``(M, D, K)`` on ``[u, theta, psi, eta]`` of the free vehicle."""
        N, n = self.params.wheels.count, self.n_modes
        z = self.params.damping_ratio if damping_ratio is None else damping_ratio
        size = 6 + N + n
        M = np.zeros((size, size))
        M[:6, :6] = self.rigid_mass
        M[3:6, 6:6 + N] = self.spin_inertia * self.wheel_axes
        M[6:6 + N, 3:6] = M[3:6, 6:6 + N].T
        M[6:6 + N, 6:6 + N] = self.spin_inertia * np.eye(N)
        e = slice(6 + N, size)
        M[e, :6] = self.participation
        M[:6, e] = self.participation.T
        M[e, e] = np.eye(n)
        K = np.zeros_like(M)
        K[e, e] = np.diag(self.omega_rad_s**2)
        D = np.zeros_like(M)
        D[e, e] = np.diag(2 * z * self.omega_rad_s)
        return M, D, K

    # ---- attitude model: translation eliminated by momentum conservation ------------------
    @cached_property
    def modal_mass(self) -> np.ndarray:
        """Modal mass with the translation of O eliminated: ``1 - L_u L_u^T / m``.

        The origin of the orbiting frame follows the vehicle's centre of mass, whose momentum
        relative to it stays zero (no external force but gravity, whose gradient across the
        metre-scale recoil is ~1e-9 N), so ``m u' + L_u^T eta' = 0`` and the bus recoils by
        ``u = -L_u^T eta / m``; what is left of the kinetic energy gives this matrix."""
        Lu = self.participation[:, 0:3]
        return np.eye(self.n_modes) - Lu @ Lu.T / self.mass_kg

    @property
    def rotation_participation(self) -> np.ndarray:
        """n_modes x 3: participation on the bus rotation about O (body axes)."""
        return self.participation[:, 3:6]

    def bus_offset_body_m(self, eta: np.ndarray) -> np.ndarray:
        """Displacement of O's bus point relative to the system centre of mass [m, body]."""
        return -self.participation[:, 0:3].T @ eta / self.mass_kg

    @cached_property
    def tip_matrix(self) -> np.ndarray:
        """(3 n_booms) x n_modes: the booms' tip displacements (body axes) from ``eta``."""
        T = np.zeros((3 * len(self.blocks), self.n_modes))
        for i, b in enumerate(self.blocks):
            T[3 * i:3 * i + 3, b.index] = b.mount.C_boom_to_body @ b.tip_shape
        return T

    def tip_deflection_body_m(self, eta: np.ndarray) -> np.ndarray:
        """n_booms x 3: elastic tip displacement of each boom relative to its root frame
        (:func:`..batch.tip_deflection`: the same sum whether one state or many)."""
        from ..batch import tip_deflection
        return tip_deflection(self.tip_matrix, np.asarray(eta, dtype=float)).reshape(-1, 3)

    @property
    def boom_names(self) -> tuple[str, ...]:
        return tuple(b.mount.name for b in self.blocks)


def load_vehicle(set_name: str = DEFAULT_SET, damping_ratio: float | None = None) -> Vehicle:
    """The vehicle of a parameter set (:data:`marsis_sim.params.PARAMETER_SETS`) from its files."""
    over = {} if damping_ratio is None else {"vehicle": {"damping_ratio": damping_ratio}}
    return Vehicle(VehicleParams.from_dict(plant_parameters(set_name, **over)))


def with_bus(v: Vehicle, **changes) -> Vehicle:
    """The same vehicle with other bus values (``bus_mass_kg``, ``bus_inertia_kgm2``, ...),
    reusing its boom modes."""
    from dataclasses import replace
    return Vehicle(replace(v.params, **changes), v.boom_modes)
