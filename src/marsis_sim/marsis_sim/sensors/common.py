"""What the sensor models share: a mounting's unit vector read and checked, two directions
normal to an axis, and the blocks of draws that make every sample a function of its seed and
index alone."""
from __future__ import annotations

from typing import Mapping

import numpy as np

from ..params import ParameterError, require_vector


def unit_vector(p: Mapping, field: str) -> np.ndarray:
    """``field`` as a unit 3-vector, or one line naming it."""
    v = require_vector(p, field, 3, -1.0, 1.0)
    if abs(np.linalg.norm(v) - 1.0) > 1e-9:
        raise ParameterError(f"parameter '{field}' must be a unit vector, got {v.tolist()}")
    return v


def normals(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors normal to ``a`` and to each other (a fixed choice)."""
    ref = np.eye(3)[int(np.argmin(np.abs(a)))]
    u = np.cross(a, ref)
    u /= np.linalg.norm(u)
    return u, np.cross(a, u)


class Draws:
    """Standard normal draws, ``width`` per sample, made ``size`` samples at a time from the
    generator seeded ``[*key, block, stream]``: sample ``k`` is the same whatever was drawn
    before it."""

    def __init__(self, key: tuple, stream: int, width: int, size: int = 256):
        self.key, self.stream, self.width, self.size = tuple(key), stream, width, size
        self._block = (-1, None)

    def block(self, b: int) -> np.ndarray:
        return np.random.default_rng([*self.key, b, self.stream]).standard_normal((self.size, self.width))

    def row(self, k: int) -> np.ndarray:
        b, i = divmod(k, self.size)
        if self._block[0] != b:
            self._block = (b, self.block(b))
        return self._block[1][i]
