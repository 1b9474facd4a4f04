"""What the spacecraft looks like at one instant: the geometry the 3D scene and the animations
draw (no ROS imports).

The bus and its appendages come from the mass budget (``mass_budget.yaml``: the boxes, plates
and discs it weighs), the booms from the vehicle's mode shapes (:mod:`..physics.vehicle.shapes`,
so that the last node of each boom is ``BoomState``'s tip), the frames from the orbit. Every
position is in the body frame, whose origin is the vehicle's centre of mass; the bus frame of
the parameter files has its origin at the centre of the bus box.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import numpy as np

from ..params import ParameterError, require

#: what the scene draws of each budget item's shape (points have no outline)
DRAWN_SHAPES = ("box", "plate", "disc")


@dataclass(frozen=True)
class SceneParams:
    """The scene node's own parameters (``scene.yaml``)."""

    rate_hz: float = 0.5                # frames per second of simulation time
    deflection_scale: float = 10.0      # the booms' elastic deflection drawn this many times [-]
    torque_arrow_m_per_nm: float = 10.0  # an arrow's length per N m of torque [m / (N m)]

    @classmethod
    def from_dict(cls, p: Mapping) -> "SceneParams":
        return cls(rate_hz=require(p, "scene.rate_hz", 0.01, 1000.0, default=cls.rate_hz),
                   deflection_scale=require(p, "scene.deflection_scale", 0.0, 1e4, default=cls.deflection_scale),
                   torque_arrow_m_per_nm=require(p, "scene.torque_arrow_m_per_nm", 0.0, 1e4,
                                                 default=cls.torque_arrow_m_per_nm))

    def every_steps(self, step_s: float) -> int:
        """A frame every this many plant steps (at least every step)."""
        return max(1, int(round(1.0 / (self.rate_hz * step_s))))


@dataclass(frozen=True)
class Solid:
    """A drawn part of the bus: a box (``size_m`` along body X, Y, Z) or a disc."""

    name: str
    shape: str                          # "box" (boxes and plates) or "disc"
    center_body_m: np.ndarray
    size_m: tuple = ()
    radius_m: float = 0.0
    axis_body: tuple = ()


@dataclass(frozen=True)
class Boom:
    name: str
    nodes_body_m: np.ndarray            # n x 3, root to tip, the deflection scaled
    hinge: np.ndarray                   # n bool: a node on a fold hinge


@dataclass(frozen=True)
class Frame:
    """The scene at one instant."""

    t_s: float
    r_mci_m: np.ndarray                 # the spacecraft's position (LVLH origin) in MCI
    q_mci_to_lvlh: np.ndarray           # scalar last
    q_lvlh_to_body: np.ndarray
    booms: tuple[Boom, ...]
    disturbance_body_nm: np.ndarray
    wheel_torque_on_bus_body_nm: np.ndarray   # the reaction of the wheels' motor torques


def solids(budget, com_bus_m) -> list[Solid]:
    """The budget's boxes, plates and discs in the body frame (``com_bus_m``: the vehicle's
    centre of mass in the bus frame)."""
    com = np.asarray(com_bus_m, dtype=float)
    out = []
    boxes = [it for it in budget.items if it.shape in ("box", "plate")]
    for it in budget.items:
        if it.shape not in DRAWN_SHAPES or any(_inside(it, b) for b in boxes if b is not it):
            continue                    # (a box inside another, as the payload in the platform: unseen)
        out.append(Solid(it.name, "disc" if it.shape == "disc" else "box", it.center_m - com,
                         tuple(it.size_m), it.radius_m, tuple(it.axis)))
    return out


def solid_bounds(s: Solid) -> tuple[np.ndarray, np.ndarray]:
    """The axis-aligned box a solid fills in the body frame ``(low, high)`` [m] (a disc: its
    square about its axis)."""
    c = np.asarray(s.center_body_m, dtype=float)
    if s.shape == "disc":
        half = np.full(3, s.radius_m)
        half[int(np.argmax(np.abs(s.axis_body)))] = 0.01
    else:
        half = np.divide(s.size_m, 2)
    return c - half, c + half


def arrow_anchors(solids_: list[Solid], clearance_m: float = 0.6) -> np.ndarray:
    """Where the torque arrows start (2 x 3, body frame [m]): off the vehicle's zenith side
    (-Y, beyond the high-gain antenna) and beside it along X (the disturbance's at -X, the
    wheels' at +X), each clear of every solid's box by ``clearance_m`` in both: an arrow along
    any body axis from there passes no solid."""
    if not solids_:
        return np.array([[-1.0, -1.0, 0.0], [1.0, -1.0, 0.0]])
    lo = np.min([solid_bounds(s)[0] for s in solids_], axis=0)
    hi = np.max([solid_bounds(s)[1] for s in solids_], axis=0)
    y = lo[1] - clearance_m
    return np.array([[lo[0] - clearance_m, y, 0.0], [hi[0] + clearance_m, y, 0.0]])


def _inside(a, b) -> bool:
    """Whether box ``a`` lies within box ``b`` (budget items, their centres and sizes)."""
    if a.shape not in ("box", "plate"):
        return False
    lo_a, hi_a = a.center_m - np.divide(a.size_m, 2), a.center_m + np.divide(a.size_m, 2)
    lo_b, hi_b = b.center_m - np.divide(b.size_m, 2), b.center_m + np.divide(b.size_m, 2)
    return bool(np.all(lo_a >= lo_b - 1e-9) and np.all(hi_a <= hi_b + 1e-9))


class SceneModel:
    """The geometry of one vehicle (the plant's parameters, as a run's ``launch/plant.params.yaml``
    holds them): ``frame()`` places it for a state."""

    def __init__(self, plant_params: Mapping, budget=None, deflection_scale: float = 1.0):
        from ..physics.orbit import KeplerOrbit, OrbitParams
        from ..physics.vehicle.mass_budget import load_budget
        self.scale = float(deflection_scale)
        self.flexible = require(plant_params, "plant.model", kind=str, default="flexible") != "rigid"
        budget = budget if budget is not None else load_budget()
        if self.flexible:                # the vehicle's modes only: no equations of motion to build
            from ..physics.vehicle import cache
            from ..physics.vehicle.model import VehicleParams
            from ..physics.vehicle.shapes import boom_nodes
            self.vehicle = v = cache.vehicle(VehicleParams.from_dict(plant_params))
            wheels = v.params.wheels
            self.nodes = boom_nodes(v)
            com = v.com_bus_m
            self.n_modes = v.n_modes
        else:
            from ..physics.spacecraft import SpacecraftParams
            wheels = SpacecraftParams.from_dict(plant_params).wheels
            self.vehicle, self.nodes, com, self.n_modes = None, [], budget.com_m, 0
        self.boom_names = tuple(b.name for b in self.nodes)
        self.wheel_axes_body = np.asarray(wheels.axes_body, dtype=float)      # 3 x N, as WheelState
        # all nodes' deflections as one product (the scene's frames; shapes.deflections_body_m
        # sums mode by mode, as BoomState's tips, at some ten times the cost)
        self._D = np.zeros((sum(3 * b.x_m.size for b in self.nodes), self.n_modes))
        self._rows, r = [], 0
        for b in self.nodes:
            n = 3 * b.x_m.size
            self._D[r:r + n, b.index] = b.deflection_matrix
            self._rows.append(slice(r, r + n))
            r += n
        self._undeformed = [b.undeformed_body_m for b in self.nodes]
        self.solids = solids(budget, com)
        self.arrow_anchors_body_m = arrow_anchors(self.solids)      # disturbance, wheels
        self.orbit = KeplerOrbit(OrbitParams.from_dict(plant_params))

    def booms(self, eta) -> tuple[Boom, ...]:
        """Each boom's nodes for the modal coordinates ``eta`` [sqrt(kg) m], deflection scaled."""
        if not self.flexible:
            return ()
        eta = np.asarray(eta, dtype=float)
        if eta.size != self.n_modes:
            raise ParameterError(f"modal coordinates: {eta.size} given, the vehicle has {self.n_modes} modes")
        d = self._D @ eta
        return tuple(Boom(b.name, u + self.scale * d[rows].reshape(-1, 3), b.hinge)
                     for b, u, rows in zip(self.nodes, self._undeformed, self._rows))

    def frame(self, t_s: float, q_lvlh_to_body, eta=(), disturbance_body_nm=(0.0, 0.0, 0.0),
              wheel_torque_nm=None) -> Frame:
        """The scene at simulation time ``t_s`` [s] (the plant's time, which the orbit is
        sampled at): attitude, modal coordinates, the disturbance torque [N m, body] and the
        wheels' applied motor torques [N m, one per wheel]."""
        o = self.orbit.sample(float(t_s))
        n = self.wheel_axes_body.shape[1]
        tw = np.zeros(n) if wheel_torque_nm is None else np.asarray(wheel_torque_nm, dtype=float)
        on_bus = -(self.wheel_axes_body[:, :tw.size] @ tw) if tw.size else np.zeros(3)
        return Frame(float(t_s), np.array(o.r_mci_m, dtype=float), np.array(o.q_mci_to_lvlh, dtype=float),
                     np.asarray(q_lvlh_to_body, dtype=float), self.booms(eta) if self.flexible else (),
                     np.asarray(disturbance_body_nm, dtype=float), on_bus)
