"""The bus's mass properties from a mass budget (``ros_ws/config/mass_budget.yaml``): items
with a mass, a shape (their own inertia about their centre) and a position, summed with the
parallel-axis theorem (no ROS imports).

Every item's own inertia is a rigid body's by construction (positive semidefinite, the
triangle inequality); :func:`realisable` checks it again, and the sum, so that a typed or
edited budget that no body could have is refused with the item named.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ...params import ParameterError, config_dir, load_yaml

SHAPES = ("box", "plate", "disc", "point")
KEYS = ("mass_kg", "shape", "size_m", "radius_m", "axis", "center_m")


@dataclass(frozen=True)
class Item:
    name: str
    mass_kg: float
    center_m: np.ndarray
    own_inertia_kgm2: np.ndarray        # about its own centre, body axes
    shape: str = "point"                # its outline, for drawing (the budget file's shapes)
    size_m: tuple = ()                  # box and plate: edge lengths along body X, Y, Z [m]
    radius_m: float = 0.0               # disc [m]
    axis: tuple = ()                    # disc: its axis, body frame

    def inertia_about(self, point_m: np.ndarray) -> np.ndarray:
        """The item's inertia about ``point_m`` (parallel-axis theorem)."""
        r = self.center_m - point_m
        return self.own_inertia_kgm2 + self.mass_kg * (float(r @ r) * np.eye(3) - np.outer(r, r))


@dataclass(frozen=True)
class Budget:
    items: tuple[Item, ...]

    @property
    def mass_kg(self) -> float:
        return float(sum(i.mass_kg for i in self.items))

    @property
    def com_m(self) -> np.ndarray:
        return sum(i.mass_kg * i.center_m for i in self.items) / self.mass_kg

    def inertia_kgm2(self, about: np.ndarray | None = None) -> np.ndarray:
        """The inertia about ``about`` (default: the budget's centre of mass) [kg m^2]."""
        p = self.com_m if about is None else np.asarray(about, dtype=float)
        J = sum(i.inertia_about(p) for i in self.items)
        return 0.5 * (J + J.T)

    def second_moments_kgm2(self) -> np.ndarray:
        """``sum m x^2, sum m y^2, sum m z^2`` about the centre of mass: each is half the sum of
        the two other moments less this one (``(J_yy + J_zz - J_xx) / 2`` for x)."""
        J = np.diag(self.inertia_kgm2())
        return 0.5 * (J.sum() - 2 * J)


def _vector(v, n: int, where: str) -> np.ndarray:
    if not isinstance(v, list) or len(v) != n or not all(isinstance(x, (int, float)) and not isinstance(x, bool)
                                                         for x in v):
        raise ParameterError(f"{where} = {v!r}: allowed {n} numbers")
    return np.array(v, dtype=float)


def own_inertia(shape: str, m: float, d: dict, where: str) -> np.ndarray:
    """The own inertia of an item of ``shape`` (see the budget file's header)."""
    if shape in ("box", "plate"):
        a, b, c = _vector(d.get("size_m"), 3, f"{where}.size_m")
        if min(a, b, c) < 0:
            raise ParameterError(f"{where}.size_m = {[a, b, c]}: allowed sizes >= 0")
        return m / 12.0 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b])
    if shape == "disc":
        r = d.get("radius_m")
        if isinstance(r, bool) or not isinstance(r, (int, float)) or r <= 0:
            raise ParameterError(f"{where}.radius_m = {r!r}: allowed a number > 0")
        n = _vector(d.get("axis"), 3, f"{where}.axis")
        if abs(np.linalg.norm(n) - 1) > 1e-9:
            raise ParameterError(f"{where}.axis = {n.tolist()}: allowed a unit vector")
        return m * r * r / 4.0 * (np.eye(3) + np.outer(n, n))
    return np.zeros((3, 3))


def load_budget(path: str | Path | None = None) -> Budget:
    """The budget of ``path`` (default: the workspace's mass_budget.yaml), every item checked."""
    from ...keycheck import check_keys, closest
    path = Path(path) if path else config_dir() / "mass_budget.yaml"
    doc = load_yaml(path, "mass budget")
    check_keys(path, doc, ("items",))
    items = []
    for name, d in (doc.get("items") or {}).items():
        where = f"{path}: items.{name}"
        if not isinstance(d, dict):
            raise ParameterError(f"{where}: allowed a mapping of {', '.join(KEYS)}")
        check_keys(path, d, KEYS, ("items", str(name)))
        m = d.get("mass_kg")
        if isinstance(m, bool) or not isinstance(m, (int, float)) or not 0 < m < 1e5:
            raise ParameterError(f"{where}.mass_kg = {m!r}: allowed a number in (0, 1e5)")
        shape = d.get("shape")
        if shape not in SHAPES:
            raise ParameterError(f"{where}.shape = {shape!r}: {closest(shape, SHAPES)}allowed {', '.join(SHAPES)}")
        items.append(Item(str(name), float(m), _vector(d.get("center_m"), 3, f"{where}.center_m"),
                          own_inertia(shape, float(m), d, where), shape,
                          tuple(d["size_m"]) if shape in ("box", "plate") else (),
                          float(d["radius_m"]) if shape == "disc" else 0.0,
                          tuple(d["axis"]) if shape == "disc" else ()))
    if not items:
        raise ParameterError(f"{path}: the budget has no items")
    b = Budget(tuple(items))
    realisable(b, str(path))
    return b


def is_rigid_body_inertia(J: np.ndarray, tol: float = 1e-9) -> bool:
    """Symmetric, positive semidefinite, and its principal moments obey the triangle
    inequality (each at most the sum of the other two)."""
    J = np.asarray(J, dtype=float)
    if not np.allclose(J, J.T, atol=tol * max(1.0, np.abs(J).max())):
        return False
    lam = np.linalg.eigvalsh(0.5 * (J + J.T))
    scale = max(lam.max(), 1e-300)
    return bool(lam.min() >= -tol * scale and lam.sum() - 2 * lam.max() >= -tol * scale)


def realisable(b: Budget, where: str = "the mass budget") -> None:
    """Every item's own inertia and the total a rigid body's; ParameterError naming the item."""
    for i in b.items:
        if not is_rigid_body_inertia(i.own_inertia_kgm2):
            raise ParameterError(f"{where}: item {i.name}: its own inertia is no rigid body's")
    if not is_rigid_body_inertia(b.inertia_kgm2()):
        raise ParameterError(f"{where}: the total inertia is no rigid body's")


def box_allows(J: np.ndarray, mass_kg: float, size_m) -> bool:
    """Whether ``mass_kg`` inside a box of ``size_m`` (centred on the centre of mass) can have
    the inertia ``J``: its second moments ``sum m x^2`` (from the principal moments, see
    :meth:`Budget.second_moments_kgm2`) cannot exceed ``m (a/2)^2`` (all the mass on the faces)."""
    d = np.diag(np.asarray(J, dtype=float))
    second = 0.5 * (d.sum() - 2 * d)
    limit = mass_kg * (np.asarray(size_m, dtype=float) / 2) ** 2
    return bool(np.all(second >= -1e-9) and np.all(second <= limit * (1 + 1e-12)))
