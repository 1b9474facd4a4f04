"""``marsis campaign worst SPEC --metric NAME``: the worst case, searched for on purpose (no
ROS imports).

The search space is the spec's dispersions, each over its bounds (a distribution without
bounds over its 0.135 % and 99.865 % points, three sigma for a normal); the spec's
``worst.zero_sum`` groups (say, a profile's levels: zero net momentum) are constraints, kept by
solving for each group's last member. scipy's differential evolution (seeded) searches it,
its population evaluated as cases by the campaign's engine, in batches; then a
conditional-gradient descent refines the best point (:func:`refine`: a finite-difference
gradient and a line search, one batch each per iteration). Every evaluated point
is a row of the results directory, as a campaign's case (``marsis campaign rerun`` replays
any). The objective is a metric to maximise (``axes.pitch.peak_error_deg``) or a requirement's
margin to minimise (``req:<requirement>``).

When the dispersions are the levels of a ``piecewise`` disturbance over [-1, 1] and the
metric is the pitch error or a boom's tip deflection, the search is compared with the physical
limit of :mod:`.bound` (a linear program for the linear closed loop), and the paper's doublet
on the same intervals with both.
"""
from __future__ import annotations

import json
import math
import re
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..params import ParameterError
from . import store
from .engines import CONNECT_TIMEOUT_S
from .spec import CampaignSpec

TAIL = 0.00135                          # the bounds of an unbounded distribution: 3 sigma


@dataclass
class Space:
    """The search variables (the free dimensions) and how a point becomes every dimension."""

    dims: list[str]                     # every dimension of the spec, in order
    free: list[str]                     # the optimiser's variables
    lo: np.ndarray
    hi: np.ndarray
    groups: list[tuple[list[str], str]] = field(default_factory=list)   # (free members, dependent)
    dep_lo: dict = field(default_factory=dict)      # a dependent member's bounds
    dep_hi: dict = field(default_factory=dict)
    fixed: dict = field(default_factory=dict)       # a ``fixed`` dispersion's value: not searched
    choices: dict = field(default_factory=dict)     # a ``choice`` dimension's Dist: searched by its index

    def full(self, x: np.ndarray) -> dict:
        d = {name: float(v) for name, v in zip(self.free, x)}
        for members, dep in self.groups:
            d[dep] = -sum(d[m] for m in members)
        d.update(self.fixed)
        for k, dist in self.choices.items():
            d[k] = dist.from_unit(d[k])
        return {k: d[k] for k in self.dims}

    def free_of(self, draws: dict) -> np.ndarray:
        return np.array([float(self.choices[k].values.index(draws[k])) if k in self.choices else draws[k]
                         for k in self.free])

    def constraints(self, lo_of: dict, hi_of: dict):
        """The dependent members' bounds as linear constraints on the free variables."""
        from scipy.optimize import LinearConstraint
        if not self.groups:
            return ()
        A = np.zeros((len(self.groups), len(self.free)))
        lb, ub = [], []
        for r, (members, dep) in enumerate(self.groups):
            for m in members:
                A[r, self.free.index(m)] = 1.0
            lb.append(-hi_of[dep])
            ub.append(-lo_of[dep])
        return LinearConstraint(A, lb, ub)


def search_space(spec: CampaignSpec, zero_sum: bool = True) -> tuple[Space, dict, dict]:
    lo_of, hi_of, fixed, choices = {}, {}, {}, {}
    for d in spec.dispersions:
        for dim in d.dims:
            dist = d.dist_of(dim)
            if dist.kind == "fixed":                # (a run length, say): held at its value
                fixed[dim] = dist.a
                continue
            if dist.kind == "choice":               # searched by its index, each value a band
                choices[dim] = dist
            lo, hi = dist.bounds()
            if not math.isfinite(lo):
                lo = dist.ppf(TAIL)
            if not math.isfinite(hi):
                hi = dist.ppf(1 - TAIL)
            lo_of[dim], hi_of[dim] = float(lo), float(hi)
    dims = spec.dims
    groups, dependent = [], set()
    for g in (spec.worst.get("zero_sum", []) if zero_sum else []):
        members = [dim for name in g for dim in _dims_of(spec, name)]
        bad = [m for m in members if m in fixed or m in choices]
        if bad:
            raise ParameterError(f"{spec.path}: worst.zero_sum: {bad[0]!r} is a {'fixed' if bad[0] in fixed else 'choice'}"
                                 f" dispersion: a zero-sum group sums numbers drawn from ranges")
        groups.append((members[:-1], members[-1]))
        dependent.add(members[-1])
    free = [k for k in dims if k not in dependent and k not in fixed]
    if not free:
        raise ParameterError(f"{spec.path}: every dispersion is fixed: nothing to search")
    return (Space(dims, free, np.array([lo_of[k] for k in free]), np.array([hi_of[k] for k in free]), groups,
                  {k: lo_of[k] for k in dependent}, {k: hi_of[k] for k in dependent}, fixed, choices), lo_of, hi_of)


def _dims_of(spec: CampaignSpec, name: str) -> list[str]:
    for d in spec.dispersions:
        if d.name == name:
            return list(d.dims)
    raise ParameterError(f"{spec.path}: worst.zero_sum names {name!r}, which is no dispersion")


def objective_of(metric: str):
    """``(column, sign)``: minimise ``sign * row[column]`` (a metric is maximised, a margin
    minimised); a row without the number (not evaluable, or a failed case) is the worst."""
    if metric.startswith("req:"):
        return f"req.{metric[4:]}.margin", 1.0
    return f"m.{metric}", -1.0


class Evaluator:
    """Points as cases, through the campaign's engine, each a row of the results directory."""

    def __init__(self, spec: CampaignSpec, out: Path, engine_name: str, workers: int, scheduler, metric: str,
                 space: Space, connect_timeout_s: float = CONNECT_TIMEOUT_S):
        from .engines import engine
        self.spec, self.out, self.space = spec, out, space
        self.column, self.sign = objective_of(metric)
        self.eng = engine(engine_name, workers, scheduler, connect_timeout_s)
        self.spec_ref = spec.ref(out)
        self.next_case = 0
        self.next_batch = 0
        self.rows: list[dict] = []
        self.best = (math.inf, None)
        self.evaluations = 0

    def values(self, rows: list[dict]) -> list[float]:
        """The objective of each row; a row without the number (not evaluable, a failed case)
        counts as the worst (1e300)."""
        out = []
        for r in rows:
            v = r.get(self.column)
            v = float(v) if v is not None and r.get("status") == "ok" else math.nan
            out.append(self.sign * v if math.isfinite(v) else 1e300)
        return out

    def check_column(self, row: dict, metric: str) -> None:
        """The objective is a column of the rows (checked on the first one)."""
        if self.column in row:
            return
        from ..keycheck import closest
        if metric.startswith("req:"):
            known = [c[4:-7] for c in row if c.startswith("req.") and c.endswith(".margin")]
            raise ParameterError(f"--metric {metric!r}: {closest(metric[4:], known)}requirements: {', '.join(known)}")
        known = [c[2:] for c in row if c.startswith("m.")]
        if row.get("status") != "ok":
            raise ParameterError(f"the first case of the search failed ({row.get('reason')}): nothing to search")
        raise ParameterError(f"--metric {metric!r}: {closest(metric, known)}a metric path such as "
                             f"axes.pitch.peak_error_deg (known: {', '.join(known[:8])}, ...)")

    def rows_of(self, points: list[dict]) -> list[dict]:
        from .engines import Batch
        ids = list(range(self.next_case, self.next_case + len(points)))
        self.next_case += len(points)
        n = max(1, self.spec.batch_cases)
        batches = []
        for j in range(0, len(ids), n):
            batches.append(Batch(self.next_batch, ids[j:j + n], points[j:j + n]))
            self.next_batch += 1
        futs = {self.eng.submit(self.spec_ref, b, self.spec.case_timeout_s): b for b in batches}
        got: dict[int, dict] = {}
        for f in self.eng.as_completed(list(futs)):
            b = futs[f]
            rows = self.eng.result(f, b)
            for r, d in zip(rows, b.draws):
                for k, v in d.items():
                    r.setdefault(f"draw.{k}", v)
            store.write_batch(self.out, b.index, rows)
            got.update({int(r["case"]): r for r in rows})
        rows = [got[i] for i in ids]
        self.rows += rows
        return rows

    def __call__(self, xs: list[np.ndarray]) -> list[float]:
        points = [self.space.full(np.asarray(x, dtype=float)) for x in xs]
        rows = self.rows_of(points)
        vals = self.values(rows)
        self.evaluations += len(vals)
        for r, v in zip(rows, vals):
            if v < self.best[0]:
                self.best = (v, r)
        return vals

    def close(self) -> None:
        self.eng.close()


def _map(evaluator: Evaluator):
    """A map-like for scipy's differential evolution: the whole population in one call."""
    def mapper(func, iterable):
        return evaluator(list(iterable))
    return mapper


def refine(ev: Evaluator, x0: np.ndarray, space: Space, groups_A, groups_lo, groups_hi, maxiter: int = 20,
           step: float = 1e-3) -> np.ndarray:
    """Conditional-gradient descent (Frank-Wolfe) from ``x0`` over the search box and its
    linear constraints: the objective's forward-difference gradient (one batch of cases), the
    vertex of the feasible set that the gradient points to (a linear program, scipy's
    ``linprog``), and a line search towards it (one batch). A convex objective, as the peak
    of a linear response is in its inputs, never rises on a full step; the line search keeps
    any other from rising. Stops when no step improves."""
    from scipy.optimize import linprog
    x = np.asarray(x0, dtype=float)
    fx = ev([x])[0]
    h = step * (space.hi - space.lo)
    for _ in range(maxiter):
        pts = []
        for i in range(x.size):                    # a step inward from the bound it may sit on
            p = x.copy()
            p[i] = x[i] + h[i] if x[i] + h[i] <= space.hi[i] else x[i] - h[i]
            pts.append(p)
        vals = ev(pts)
        grad = np.array([(vals[i] - fx) / (pts[i][i] - x[i]) for i in range(x.size)])
        lp = linprog(grad, A_ub=None if groups_A is None else np.vstack([groups_A, -groups_A]),
                     b_ub=None if groups_A is None else np.concatenate([groups_hi, -groups_lo]),
                     bounds=list(zip(space.lo, space.hi)), method="highs")
        if lp.status != 0:
            break
        d = np.asarray(lp.x) - x
        if grad @ d >= -1e-15 * max(abs(fx), 1.0):  # no descent direction left: a stationary vertex
            break
        ts = (1.0, 0.5, 0.25, 0.1)
        cand = [np.clip(x + t * d, space.lo, space.hi) for t in ts]
        fv = ev(cand)
        j = int(np.argmin(fv))
        if fv[j] >= fx:
            break
        x, fx = cand[j], fv[j]
    return vertex_search(ev, x, fx, space, maxiter)


def vertex_search(ev: Evaluator, x: np.ndarray, fx: float, space: Space, maxiter: int = 20) -> np.ndarray:
    """At a vertex of the box (every variable at a bound; a convex objective's optimum is one),
    the neighbouring vertices, one batch per round: each variable moved to its other bound,
    or, for a zero-sum group, a pair of its members exchanged (one up, one down, so that the
    sum stays); the best that improves is taken, until none does."""
    lo, hi = space.lo, space.hi
    tol = 1e-9 * np.maximum(hi - lo, 1e-300)
    grouped = {m for members, _ in space.groups for m in members}
    for _ in range(maxiter):
        at_lo, at_hi = np.abs(x - lo) <= tol, np.abs(x - hi) <= tol
        if not (at_lo | at_hi).all():
            return x                                  # not a vertex: nothing to do here
        moves = []
        for i, name in enumerate(space.free):
            if name not in grouped:
                y = x.copy()
                y[i] = hi[i] if at_lo[i] else lo[i]
                moves.append(y)
        for members, dep in space.groups:
            idx = [space.free.index(m) for m in members]
            for i in idx:
                for j in idx:
                    if at_hi[i] and at_lo[j]:          # exchange: i goes down, j up
                        y = x.copy()
                        y[i], y[j] = y[i] - (hi[i] - lo[i]), y[j] + (hi[j] - lo[j])
                        moves.append(y)
            for i in idx:                              # or with the dependent member (the check below)
                y = x.copy()
                y[i] = lo[i] if at_hi[i] else hi[i]
                moves.append(y)
        moves = [m for m in moves if _feasible(m, space)]
        if not moves:
            return x
        fv = ev(moves)
        j = int(np.argmin(fv))
        if fv[j] >= fx:
            return x
        x, fx = moves[j], fv[j]
    return x


def _feasible(x: np.ndarray, space: Space) -> bool:
    """Inside the box, and each group's dependent member inside its bounds."""
    if np.any(x < space.lo - 1e-12) or np.any(x > space.hi + 1e-12):
        return False
    full = space.full(x)
    return all(space.dep_lo[dep] - 1e-9 <= full[dep] <= space.dep_hi[dep] + 1e-9 for _, dep in space.groups)


def bound_output(metric: str) -> str | None:
    if metric == "axes.pitch.peak_error_deg":
        return "pitch"
    m = re.fullmatch(r"booms\.(\w+)\.peak_tip_deflection_m", metric)
    return f"tip:{m[1]}" if m else None


def levels_search(spec: CampaignSpec) -> bool:
    """The dispersions are exactly the levels of the scenario's piecewise disturbance over
    [-1, 1] (the case the linear program bounds)."""
    want = re.compile(r"nodes\.disturbance\.profile\.levels\[(\d+)\]")
    idx = []
    for d in spec.dispersions:
        if len(d.paths) != 1 or d.how != "value" or not want.fullmatch(d.paths[0]) or d.dist.kind != "uniform" \
                or d.dist.bounds() != (-1.0, 1.0):
            return False
        idx.append(int(want.fullmatch(d.paths[0])[1]))
    prof = ((spec.scenario.get("nodes", {}).get("disturbance", {}) or {}).get("overrides", {}) or {}).get("profile", {})
    return prof.get("kind") == "piecewise" and sorted(idx) == list(range(len(prof.get("levels", []))))


@dataclass
class WorstResult:
    metric: str
    value: float                        # the worst value found (the metric, or the margin)
    case: int
    draws: dict
    evaluations: int
    wall_s: float
    limit: dict | None = None           # the linear program's, with the doublet's and the search's fractions


def search(spec: CampaignSpec, metric: str, out: Path, engine_name: str = "local", workers: int = 2,
           scheduler=None, popsize: int = 10, maxiter: int = 30, seed: int | None = None, zero_sum: bool = True,
           refine_iter: int = 20, quiet: bool = False, connect_timeout_s: float = CONNECT_TIMEOUT_S) -> WorstResult:
    """The worst case of ``metric`` over the spec's dispersions (see the module doc)."""
    from scipy.optimize import differential_evolution
    t0 = time.monotonic()
    space, lo_of, hi_of = search_space(spec, zero_sum)
    out = Path(out).resolve()
    _check_out(out)
    ev = Evaluator(spec, out, engine_name, workers, scheduler, metric, space, connect_timeout_s)
    try:
        _begin(out, spec, metric, zero_sum)
    except BaseException:
        ev.close()
        raise
    say = (lambda *a: None) if quiet else (lambda *a: print("[worst]", *a, flush=True))
    try:
        mid = 0.5 * (space.lo + space.hi)                  # the box's centre first: the metric's name checked
        ev.check_column(ev.rows_of([space.full(mid)])[0], metric)
        cons = space.constraints(lo_of, hi_of)
        gen = {"n": 0}

        def progress(xk, convergence=None):
            gen["n"] += 1
            say(f"generation {gen['n']}: {ev.evaluations} cases, best {metric} = {_shown(ev)}")
        de = differential_evolution(lambda x: 0.0, list(zip(space.lo, space.hi)), constraints=cons or (),
                                    seed=spec.seed if seed is None else seed, popsize=popsize, maxiter=maxiter,
                                    polish=False, workers=_map(ev), updating="deferred", tol=1e-8,
                                    callback=progress, init="latinhypercube")
        x_best = de.x if ev.best[1] is None else space.free_of(
            {k[len("draw."):]: v for k, v in ev.best[1].items() if k.startswith("draw.")})
        if refine_iter > 0:
            A = None if not cons else np.asarray(cons.A, dtype=float)
            lo_c = None if not cons else np.asarray(cons.lb, dtype=float)
            hi_c = None if not cons else np.asarray(cons.ub, dtype=float)
            refine(ev, np.asarray(x_best, dtype=float), space, A, lo_c, hi_c, refine_iter)
            say(f"refined: {ev.evaluations} cases, best {metric} = {_shown(ev)}")
        value, row = ev.best
        res = WorstResult(metric, -value if ev.sign < 0 else value, int(row["case"]),
                          {k[len("draw."):]: _number_or_value(v) for k, v in row.items() if k.startswith("draw.")},
                          ev.evaluations, time.monotonic() - t0)
        out_name = bound_output(metric)
        if out_name and levels_search(spec):
            res.limit = _limit(spec, ev, out_name, res.value, zero_sum)
    finally:
        ev.close()
    (out / "worst.json").write_text(json.dumps(res.__dict__, indent=1, default=float))
    return res


def _number_or_value(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return v                     # a choice's value


def _shown(ev: Evaluator) -> str:
    v = ev.best[0]
    return "-" if not math.isfinite(v) or v >= 1e299 else f"{(-v if ev.sign < 0 else v):.6g}"


def _limit(spec: CampaignSpec, ev: Evaluator, output: str, found: float, zero_sum: bool) -> dict:
    """The linear program's limit at the control period, the program over the search's own
    levels, the doublet on the same intervals and the limit's optimal profile run on the
    nonlinear plant, and the search's value, each as a fraction of the limit."""
    from .bound import disturbance_bound
    from .case import base_scenario
    sc = base_scenario(spec)
    b = disturbance_bound(sc, output, zero_sum=True)          # (its bound_box: without the constraint)
    limit = b.limit(zero_sum)
    N = len(ev.space.dims)
    doublet = None
    if N % 2 == 0:
        levels = [1.0] * (N // 2) + [-1.0] * (N // 2)
        (row,) = ev.rows_of([{k: v for k, v in zip(ev.space.dims, levels)}])
        doublet = float(row.get(ev.column, math.nan))
    best_levels = b.levels_step if zero_sum else b.levels_box_step
    lp_nonlinear = None if best_levels is None else _run_profile(spec, sc, ev.column, best_levels)
    frac = (lambda v: None if v is None else v / limit)
    return {"output": b.output, "zero_sum": zero_sum, "limit": limit, "step_s": b.step_s,
            "limit_zero_sum": b.bound_step if b.bound_step is not None else b.bound,
            "limit_box": b.bound_box_step if b.bound_box_step is not None else b.bound_box,
            "limit_over_levels": b.bound if zero_sum else b.bound_box,
            "levels_fraction": frac(b.bound if zero_sum else b.bound_box),
            "norm_upper": b.norm_upper, "levels": b.levels.tolist() if zero_sum else b.levels_box.tolist(),
            "levels_at_step": None if best_levels is None else best_levels.tolist(),
            "doublet_linear": b.doublet, "doublet": doublet, "search": found,
            "limit_profile_nonlinear": lp_nonlinear, "limit_profile_fraction": frac(lp_nonlinear),
            "doublet_fraction": frac(doublet), "search_fraction": found / limit}


def _run_profile(spec: CampaignSpec, sc, column: str, levels) -> float:
    """The metric ``column`` of the base scenario with its disturbance one level per control
    period (``levels``), on the nonlinear plant in process (a case outside the search's rows)."""
    from .case import Case, _absolute
    from .inprocess import run_case
    prof = dict(sc.merged["disturbance"]["profile"])
    d = _absolute(spec, spec.scenario)                  # (a deep copy of the spec's scenario)
    dist = d["nodes"]["disturbance"].setdefault("overrides", {})
    dist["profile"] = {**(dist.get("profile") or {}), "kind": "piecewise", "pulse_s": sc.step_s,
                       "start_s": prof["start_s"], "levels": [float(x) for x in levels]}
    d["name"] = f"{spec.name}_limit_profile"
    row = run_case(spec, Case(-1, {}, d))
    return float(row.get(column, math.nan))


def _check_out(out: Path) -> None:
    if store.read_manifest(out) or (out / store.RESULTS).exists():
        raise ParameterError(f"{out} holds results already: give another --out")
    store.check_out(out, resume=False)


def _begin(out: Path, spec: CampaignSpec, metric: str, zero_sum: bool) -> None:
    """The search's results directory (checked by :func:`_check_out` before the engine starts)."""
    out.mkdir(parents=True, exist_ok=True)
    (out / store.RESULTS).mkdir()
    (out / "spec.yaml").write_text(spec.text)
    head = store.header(spec, spec.cases)
    store.append(out, {**head, "sampling": "worst", "metric": metric, "zero_sum": zero_sum})
