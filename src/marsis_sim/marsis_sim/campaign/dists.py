"""The distributions a dispersion draws from, and the samplers (no ROS imports).

Each distribution maps a uniform number ``u`` in [0, 1) to a value by its inverse CDF
(:meth:`Dist.ppf`), which the quasi-random samplers (Latin hypercube, scrambled Sobol:
``scipy.stats.qmc``) use; the pseudo-random sampler draws with :meth:`Dist.draw` from a
generator of its own per case and dispersion. The truncated normal is the normal restricted
to its bounds, drawn by its inverse CDF (a uniform number through it, never by rejection):
it never leaves them, is not piled up at them as clamping would, and a pair of bounds far in
a tail (little probability inside them) costs nothing more and cannot fail.

    {dist: uniform, low, high}      {dist: normal, mean, sigma}
    {dist: truncnormal, mean, sigma, low, high}   {dist: loguniform, low, high}
    {dist: choice, values: [...], weights: [...]} (weights optional)   {dist: fixed, value}
"""
from __future__ import annotations

import hashlib
import math
from dataclasses import dataclass

import numpy as np

from ..params import ParameterError

KINDS = ("uniform", "normal", "truncnormal", "loguniform", "choice", "fixed")
KEYS = {"uniform": ("low", "high"), "normal": ("mean", "sigma"), "truncnormal": ("mean", "sigma", "low", "high"),
        "loguniform": ("low", "high"), "choice": ("values", "weights"), "fixed": ("value",)}
OPTIONAL = {"weights"}
#: an unbounded (normal) dispersion is checked against its parameter's range at mean +/- this
#: many sigmas: a draw beyond is a 1.5e-23 event, inside it any value is a draw it can make
UNBOUNDED_SIGMAS = 10.0


def _number(v, where: str) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise ParameterError(f"{where} = {v!r}: allowed a finite number")
    return float(v)


@dataclass(frozen=True)
class Dist:
    kind: str
    a: float = 0.0            # low | mean | value
    b: float = 0.0            # high | sigma
    low: float = -math.inf    # truncnormal bounds
    high: float = math.inf
    values: tuple = ()        # choice
    weights: tuple = ()

    @classmethod
    def from_dict(cls, d, where: str) -> "Dist":
        """A distribution from its mapping; ParameterError naming ``where`` and the key."""
        from ..keycheck import closest
        if not isinstance(d, dict) or "dist" not in d:
            raise ParameterError(f"{where}: allowed a mapping with 'dist' ({', '.join(KINDS)}), got {d!r}")
        kind = d["dist"]
        if kind not in KINDS:
            raise ParameterError(f"{where}.dist = {kind!r}: {closest(kind, KINDS)}allowed {', '.join(KINDS)}")
        allowed = KEYS[kind]
        for k in d:
            if k != "dist" and k not in allowed:
                raise ParameterError(f"{where}: unknown key '{k}' for dist {kind}: {closest(k, allowed)}"
                                     f"known: {', '.join(allowed)}")
        for k in allowed:
            if k not in d and k not in OPTIONAL:
                raise ParameterError(f"{where}: dist {kind} needs '{k}'")
        if kind == "choice":
            values = d["values"]
            if not isinstance(values, list) or not values:
                raise ParameterError(f"{where}.values = {values!r}: allowed a non-empty list")
            w = d.get("weights")
            if w is None:
                w = [1.0] * len(values)
            if not isinstance(w, list) or len(w) != len(values) or any(
                    _number(x, f"{where}.weights") < 0 for x in w) or sum(w) <= 0:
                raise ParameterError(f"{where}.weights = {w!r}: allowed {len(values)} numbers >= 0, not all 0")
            total = float(sum(w))
            return cls(kind, values=tuple(values), weights=tuple(float(x) / total for x in w))
        if kind == "fixed":
            return cls(kind, a=d["value"]) if not isinstance(d["value"], (int, float)) or isinstance(
                d["value"], bool) else cls(kind, a=_number(d["value"], f"{where}.value"))
        nums = {k: _number(d[k], f"{where}.{k}") for k in allowed}
        if kind in ("uniform", "loguniform"):
            if not nums["low"] < nums["high"]:
                raise ParameterError(f"{where}: low = {nums['low']:g} must be below high = {nums['high']:g}")
            if kind == "loguniform" and nums["low"] <= 0:
                raise ParameterError(f"{where}.low = {nums['low']:g}: a log-uniform distribution needs low > 0")
            return cls(kind, nums["low"], nums["high"])
        if nums["sigma"] <= 0:
            raise ParameterError(f"{where}.sigma = {nums['sigma']:g}: allowed a number > 0")
        if kind == "normal":
            return cls(kind, nums["mean"], nums["sigma"])
        if not nums["low"] < nums["high"]:
            raise ParameterError(f"{where}: low = {nums['low']:g} must be below high = {nums['high']:g}")
        if not (nums["low"] <= nums["mean"] + 8 * nums["sigma"] and nums["high"] >= nums["mean"] - 8 * nums["sigma"]):
            raise ParameterError(f"{where}: the bounds hold no probability of the normal")
        return cls(kind, nums["mean"], nums["sigma"], nums["low"], nums["high"])

    # ---- values ---------------------------------------------------------------------------
    def ppf(self, u: float):
        """The value at probability ``u`` in [0, 1) (the inverse CDF)."""
        from scipy import stats
        if self.kind == "uniform":
            return self.a + (self.b - self.a) * u
        if self.kind == "loguniform":
            return math.exp(math.log(self.a) + (math.log(self.b) - math.log(self.a)) * u)
        if self.kind == "normal":
            return float(stats.norm.ppf(u, self.a, self.b))
        if self.kind == "truncnormal":
            lo, hi = (self.low - self.a) / self.b, (self.high - self.a) / self.b
            if hi <= 0:        # all in the lower tail: its mirror image, where scipy's tail is exact
                z = -float(stats.truncnorm.ppf(1.0 - u, -hi, -lo))
            else:
                z = float(stats.truncnorm.ppf(u, lo, hi))
            return float(min(max(self.a + self.b * z, self.low), self.high))
        if self.kind == "choice":
            return self.values[min(int(np.searchsorted(np.cumsum(self.weights), u, side="right")),
                                   len(self.values) - 1)]
        return self.a

    def draw(self, rng: np.random.Generator):
        """One pseudo-random value (the truncated normal by its inverse CDF)."""
        if self.kind == "normal":
            return float(rng.normal(self.a, self.b))
        return self.ppf(float(rng.random()))

    def support(self) -> tuple[float, float]:
        """Everything a draw can be: (-inf, inf) for a normal (see :data:`UNBOUNDED_SIGMAS`)."""
        if self.kind == "normal":
            return -math.inf, math.inf
        if self.kind == "truncnormal":
            return self.low, self.high
        return self.bounds()

    def bounds(self) -> tuple[float, float]:
        """The search box of a worst-case search: the support, or mean +/- 3 sigma for a normal."""
        if self.kind in ("uniform", "loguniform"):
            return self.a, self.b
        if self.kind == "normal":
            return self.a - 3 * self.b, self.a + 3 * self.b
        if self.kind == "truncnormal":
            return max(self.low, self.a - 3 * self.b), min(self.high, self.a + 3 * self.b)
        if self.kind == "choice":
            return 0.0, float(len(self.values)) - 1e-9
        return (self.a, self.a) if isinstance(self.a, float) else (0.0, 0.0)

    def from_unit(self, x: float):
        """The value at ``x`` in :meth:`bounds` (a worst-case search's coordinate)."""
        if self.kind == "choice":
            return self.values[min(int(x), len(self.values) - 1)]
        return self.a if self.kind == "fixed" else float(x)

    def cdf(self, x: float) -> float:
        """For the tests' Kolmogorov-Smirnov checks."""
        from scipy import stats
        if self.kind == "uniform":
            return stats.uniform.cdf(x, self.a, self.b - self.a)
        if self.kind == "loguniform":
            return stats.loguniform.cdf(x, self.a, self.b)
        if self.kind == "normal":
            return stats.norm.cdf(x, self.a, self.b)
        if self.kind == "truncnormal":
            return stats.truncnorm.cdf(x, (self.low - self.a) / self.b, (self.high - self.a) / self.b, self.a, self.b)
        raise ValueError(f"no continuous CDF for {self.kind}")


def stream_key(name: str) -> int:
    """A dispersion's own stream: a stable 32-bit number from its name."""
    return int.from_bytes(hashlib.sha256(name.encode()).digest()[:4], "little")


def case_rng(seed: int, case: int, name: str) -> np.random.Generator:
    """Case ``case``'s generator for dispersion ``name``: ``SeedSequence(seed, spawn_key=(case,
    key(name)))``, so that adding a dispersion or more cases leaves the others' draws as they were."""
    return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(case, stream_key(name))))


SAMPLINGS = ("random", "lhs", "sobol", "saltelli")


def unit_points(sampling: str, n: int, dims: int, seed: int) -> np.ndarray:
    """n x dims points in [0, 1) of a quasi-random design: ``lhs`` (Latin hypercube of n),
    ``sobol`` (scrambled; the first n of the sequence, so a larger campaign keeps them)."""
    from scipy.stats import qmc
    if dims == 0:
        return np.zeros((n, 0))
    if sampling == "lhs":
        return qmc.LatinHypercube(d=dims, seed=seed).random(n)
    if sampling == "sobol":
        m = max(int(math.ceil(math.log2(max(n, 2)))), 1)
        return qmc.Sobol(d=dims, scramble=True, seed=seed).random_base2(m)[:n]
    raise ValueError(sampling)
