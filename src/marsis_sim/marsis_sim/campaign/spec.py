"""A campaign spec (``ros_ws/campaigns/*.yaml``), checked whole before any case runs (no ROS).

    campaign:
      name: ...                     # a plain file name (the results directory's default)
      scenario: FILE                # the base scenario (ros_ws/scenarios, or relative to the spec)
      requirements: FILE            # the SIL requirements (ros_ws/requirements, or relative)
      cases: 1109                   # a saltelli design runs cases * (2 D + 2)
      seed: 1
      tier: inprocess               # inprocess | ros
      sampling: random              # random | lhs | sobol | saltelli
      controller: module:function   # in process: factory(parameters, step_s) -> step(outputs) -> torques
      batch_cases: 16               # cases per task of the engine, at most
      case_timeout_s: 120           # wall time of one case
      keep_bags: failed             # ros tier: all | failed | none
      controller_command: CMD       # ros tier: the controller in place of the scenario's adcs
    dispersions:
      NAME: {path: nodes.plant.vehicle.damping_ratio, value: {dist: uniform, low: 0.01, high: 0.05}}
      NAME: {paths: [P1, P2], scale: {dist: uniform, low: 0.9, high: 1.1}}     # one draw, each path
      NAME: {inertia: nodes.plant.vehicle.bus.inertia_kgm2, scale: DIST, rotation_deg: DIST}
    worst:                          # marsis campaign worst only
      zero_sum: [[NAME, NAME, ...]] # these dispersions' values sum to zero

A path is ``nodes.<node>.<parameter>`` (the parameter as the node's files spell it, ``[i]`` for
an element of a list), ``faults.<key>`` (the scenario's fault injection) or
``scenario.duration_s`` (the run's length: a campaign that judges a settling needs a run long
enough to show it held). ``value`` sets the
parameter, ``scale`` multiplies the base scenario's value. An ``inertia`` dispersion scales the
tensor's three principal moments by three draws and turns its principal axes by three small
rotations about the body axes: every tensor it can make is valid (positive definite, the
triangle inequality), since the pre-flight checks the corners of the scale box, and
inequalities linear in the moments hold inside a box when they hold at its corners.
"""
from __future__ import annotations

import copy
import hashlib
import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..params import ParameterError, config_dir, load_yaml
from ..keycheck import check_keys, closest, key_lines
from .dists import SAMPLINGS, Dist, case_rng, unit_points

#: every key of a campaign spec's ``campaign:`` mapping: (meaning, default)
CAMPAIGN_SCHEMA = {
    "name": ("campaign name, a plain file name", "required"),
    "scenario": ("the base scenario: a file in ros_ws/scenarios, or a path relative to the spec", "required"),
    "requirements": ("the SIL requirements file (ros_ws/requirements, or relative to the spec)",
                     "`paper_closed_loop.yaml`"),
    "cases": ("number of cases (a saltelli design runs cases x (2 D + 2)), 1..1e6", "required"),
    "seed": ("seed of every draw, 0..2^32-1", "0"),
    "tier": ("`inprocess`: the loop in one process, no ROS; `ros`: each case a real `marsis launch`", "`inprocess`"),
    "sampling": ("`random` (SeedSequence per case and dispersion), `lhs`, `sobol` (scrambled), `saltelli` "
                 "(Sobol indices with SALib)", "`random`"),
    "controller": ("in process: `module:function` or `file.py:function` returning `step(outputs) -> torques` "
                   "from `(parameters, step_s)`; it replaces the scenario's `adcs` or `controller` node (which "
                   "the ros tier runs)", "`marsis_adcs.inprocess:controller` for an `adcs` node"),
    "controller_command": ("ros tier: the controller's command line, run in place of the scenario's `adcs` "
                           "(as `marsis sil --controller`); `{spec_dir}` is the spec's directory",
                           "the scenario's controller"),
    "batch_cases": ("cases per task sent to a worker at most (the cases shared evenly between the workers), 1..10000", "16"),
    "case_timeout_s": ("wall time a case may take before it is stopped and recorded as timed out [s]", "300"),
    "keep_bags": ("ros tier: keep `all` bags, only the `failed` cases' bags, or `none`", "`failed`"),
}
#: the scenario's own keys a dispersion may set
SCENARIO_PATHS = ("scenario.duration_s",)
DISPERSION_KEYS = ("path", "paths", "inertia", "value", "scale", "rotation_deg")
TIERS = ("inprocess", "ros")
KEEP = ("all", "failed", "none")


@dataclass(frozen=True)
class Dispersion:
    name: str
    paths: tuple              # each "nodes.<node>.<a.b.c>[i]" or "faults.<a.b>"
    how: str                  # value | scale | inertia
    dist: Dist
    rotation: Dist | None = None

    @property
    def dims(self) -> tuple[str, ...]:
        """The names of its random numbers (one, or six for an inertia)."""
        if self.how != "inertia":
            return (self.name,)
        return tuple(f"{self.name}.scale[{i}]" for i in range(3)) + (
            tuple(f"{self.name}.rotation[{i}]" for i in range(3)) if self.rotation else ())

    def dist_of(self, dim: str) -> Dist:
        return self.rotation if ".rotation[" in dim else self.dist


@dataclass
class CampaignSpec:
    path: Path
    name: str
    scenario_path: Path
    requirements_path: Path
    cases: int
    seed: int
    tier: str
    sampling: str
    controller: str | None
    batch_cases: int
    case_timeout_s: float
    keep_bags: str
    dispersions: list[Dispersion]
    controller_command: str | None = None
    worst: dict = field(default_factory=dict)      # the worst-case search's constraints
    scenario: dict = field(repr=False, default_factory=dict)      # the base scenario file, parsed
    text: str = field(repr=False, default="")
    results_dir: str | None = None      # where a running campaign writes (the ros tier's bags)

    # ---- loading ------------------------------------------------------------------------
    @classmethod
    def load(cls, path: str | Path, cases: int | None = None, preflight: bool = True) -> "CampaignSpec":
        """The spec at ``path`` (``cases``: its number of cases instead of the file's), checked
        whole by :func:`.case.preflight` unless ``preflight`` is False (a case process, whose
        coordinator has checked it, and which verifies the digest)."""
        from ..scenario.model import check_run_name
        path = Path(path).resolve()
        doc = load_yaml(path, "campaign spec")
        check_keys(path, doc, ("campaign", "dispersions", "worst"))
        c = doc.get("campaign")
        if not isinstance(c, dict):
            raise ParameterError(f"{path}: a campaign spec holds a mapping 'campaign:' (and 'dispersions:')")
        check_keys(path, c, tuple(CAMPAIGN_SCHEMA), ("campaign",))
        lines = key_lines(path)

        def where(*key):
            return f"{path}:{lines.get(key, '?')}: '{'.'.join(key)}'"
        for k in ("name", "scenario", "cases"):
            if k not in c:
                raise ParameterError(f"{path}: 'campaign.{k}' is required ({CAMPAIGN_SCHEMA[k][0]})")
        check_run_name(c["name"], where("campaign", "name"))
        n = cases if cases is not None else c["cases"]
        _int(n, where("campaign", "cases") if cases is None else "--cases", 1, 10**6)
        seed = _int(c.get("seed", 0), where("campaign", "seed"), 0, 2**32 - 1)
        tier = _choice(c.get("tier", "inprocess"), TIERS, where("campaign", "tier"))
        sampling = _choice(c.get("sampling", "random"), SAMPLINGS, where("campaign", "sampling"))
        keep = _choice(c.get("keep_bags", "failed"), KEEP, where("campaign", "keep_bags"))
        batch = _int(c.get("batch_cases", 16), where("campaign", "batch_cases"), 1, 10000)
        timeout = c.get("case_timeout_s", 300.0)
        if isinstance(timeout, bool) or not isinstance(timeout, (int, float)) or not 0.1 <= timeout <= 1e6:
            raise ParameterError(f"{where('campaign', 'case_timeout_s')} = {timeout!r}: allowed a number in [0.1, 1e6]")
        scen = _find(path, c["scenario"], "scenarios", where("campaign", "scenario"))
        req = _find(path, c.get("requirements", "paper_closed_loop.yaml"), "requirements",
                    where("campaign", "requirements"))
        ctrl = c.get("controller")
        if ctrl is not None and (not isinstance(ctrl, str) or ":" not in ctrl):
            raise ParameterError(f"{where('campaign', 'controller')} = {ctrl!r}: allowed 'module:function' or "
                                 f"'file.py:function'")
        ccmd = c.get("controller_command")
        if ccmd is not None and (not isinstance(ccmd, str) or not ccmd.strip()):
            raise ParameterError(f"{where('campaign', 'controller_command')} = {ccmd!r}: allowed a command line "
                                 f"(a string)")
        disp_d = doc.get("dispersions") or {}
        if not isinstance(disp_d, dict):
            raise ParameterError(f"{path}: 'dispersions' must be a mapping of names to dispersions")
        disps = [_dispersion(path, name, d, lines) for name, d in disp_d.items()]
        worst = _worst(path, doc.get("worst"), {d.name for d in disps}, lines)
        spec = cls(path, c["name"], scen, req, int(n), seed, tier, sampling, ctrl, batch, float(timeout), keep, disps,
                   ccmd, worst, load_yaml(scen, "scenario file"), path.read_text())
        if preflight:
            from .case import preflight as check
            check(spec)
        return spec

    def ref(self, out_dir: str | Path) -> tuple:
        """What a case process is told of the campaign writing to ``out_dir``: (the spec's path,
        its cases, its digest, the results directory)."""
        return (str(self.path), self.cases, self.digest(), str(Path(out_dir).resolve()))

    # ---- identity -----------------------------------------------------------------------
    def identity(self) -> dict:
        """What defines every case but the number of cases: the spec (without ``cases``, and
        without how the cases are run, which no row depends on: ``batch_cases`` (rows are
        the same bits in any batch) and ``case_timeout_s`` (the limit a hung case is stopped
        at)) and the SHA-256 of each file it names (scenario, requirements, the scenario's
        parameter files)."""
        doc = load_yaml(self.path, "campaign spec")
        for k in RUN_OPTIONS:
            doc["campaign"].pop(k, None)
        files = {f"{Path(f).parent.name}/{Path(f).name}": hashlib.sha256(Path(f).read_bytes()).hexdigest()[:16]
                 for f in [self.scenario_path, self.requirements_path, *self.parameter_files()]}
        return {"spec": json.loads(json.dumps(doc, default=str)), "files": files}

    def digest(self) -> str:
        """A hash of :meth:`identity`."""
        return hashlib.sha256(json.dumps(self.identity(), sort_keys=True).encode()).hexdigest()[:20]

    def parameter_files(self) -> list[Path]:
        from ..scenario.model import Scenario
        sc = Scenario.load(self.scenario_path)
        return sorted({f for spec in sc.nodes.values() for f in spec.params})

    @property
    def total_cases(self) -> int:
        d = len(self.dims)
        return self.cases * (2 * d + 2) if self.sampling == "saltelli" else self.cases

    @property
    def dims(self) -> list[str]:
        return [dim for d in self.dispersions for dim in d.dims]

    # ---- draws ---------------------------------------------------------------------------
    def draws(self, case: int) -> dict[str, float]:
        """Every random number of case ``case`` (by dimension name), whatever the other cases."""
        if self.sampling == "random":
            return {dim: d.dist_of(dim).draw(case_rng(self.seed, case, dim)) for d in self.dispersions
                    for dim in d.dims}
        u = self._unit_points()[case]
        out = {}
        i = 0
        for d in self.dispersions:
            for dim in d.dims:
                out[dim] = d.dist_of(dim).ppf(float(u[i]))
                i += 1
        return out

    def _unit_points(self) -> np.ndarray:
        pts = getattr(self, "_pts", None)
        if pts is None:
            if self.sampling == "saltelli":
                pts = saltelli_points(self.cases, len(self.dims), self.seed)
            else:
                pts = unit_points(self.sampling, self.total_cases, len(self.dims), self.seed)
            self._pts = pts
        return pts


#: campaign keys that say how the cases are run, not what they are (not in the identity)
RUN_OPTIONS = ("cases", "batch_cases", "case_timeout_s")


def identity_changes(old: dict, new: dict) -> list[str]:
    """What differs between two :meth:`CampaignSpec.identity`: spec keys (dotted, with both
    values) and files."""
    out = []

    def walk(a, b, path):
        if isinstance(a, dict) and isinstance(b, dict):
            for k in sorted(set(a) | set(b), key=str):
                walk(a.get(k), b.get(k), f"{path}.{k}" if path else str(k))
        elif a != b:
            out.append(f"{path}: {a!r} -> {b!r}")
    walk(old.get("spec", {}), new.get("spec", {}), "")
    of, nf = old.get("files", {}), new.get("files", {})
    for f in sorted(set(of) | set(nf)):
        if of.get(f) != nf.get(f):
            out.append(f"file {f} " + ("changed" if f in of and f in nf else "added" if f in nf else "no longer used"))
    return out


def saltelli_points(n: int, dims: int, seed: int) -> np.ndarray:
    """SALib's Saltelli design (first- and total-order, with second order) on [0, 1]^dims,
    clipped inside the open interval so that every inverse CDF is finite."""
    from SALib.sample import sobol as sobol_sample
    problem = {"num_vars": dims, "names": [f"x{i}" for i in range(dims)], "bounds": [[0.0, 1.0]] * dims}
    pts = sobol_sample.sample(problem, n, calc_second_order=True, scramble=True, seed=seed)
    return np.clip(pts, 1e-12, 1 - 1e-12)


def _int(v, where: str, lo: int, hi: int) -> int:
    if isinstance(v, bool) or not isinstance(v, int) or not lo <= v <= hi:
        raise ParameterError(f"{where} = {v!r}: allowed an integer in [{lo}, {hi}]")
    return v


def _choice(v, allowed, where: str) -> str:
    if v not in allowed:
        raise ParameterError(f"{where} = {v!r}: {closest(v, allowed)}allowed {', '.join(allowed)}")
    return v


def _find(spec_path: Path, name, kind: str, where: str) -> Path:
    if not isinstance(name, str):
        raise ParameterError(f"{where} = {name!r}: allowed a file name")
    shipped, beside = config_dir().parent / kind / name, spec_path.parent / name
    for cand in ((shipped, beside) if "/" not in name else (beside,)):
        if cand.is_file():
            return cand.resolve()
    raise ParameterError(f"{where} = {name!r}: no such file (a name in ros_ws/{kind}, or a path relative to the spec)")


def _dispersion(path: Path, name, d, lines) -> Dispersion:
    where = f"{path}:{lines.get(('dispersions', str(name)), '?')}: dispersions.{name}"
    if not isinstance(d, dict):
        raise ParameterError(f"{where}: allowed a mapping of {', '.join(DISPERSION_KEYS)}")
    check_keys(path, d, DISPERSION_KEYS, ("dispersions", str(name)))
    targets = [k for k in ("path", "paths", "inertia") if k in d]
    if len(targets) != 1:
        raise ParameterError(f"{where}: give one of path, paths or inertia (the parameter it sets), got "
                             f"{targets or 'none'}")
    how = [k for k in ("value", "scale") if k in d]
    if len(how) != 1:
        raise ParameterError(f"{where}: give one of value (the parameter's value) or scale (a factor on the base "
                             f"value), got {how or 'none'}")
    if targets[0] == "inertia" and how[0] != "scale":
        raise ParameterError(f"{where}: an inertia dispersion scales its principal moments: give 'scale'")
    if "rotation_deg" in d and targets[0] != "inertia":
        raise ParameterError(f"{where}.rotation_deg: only an inertia dispersion turns its axes")
    paths = d["paths"] if targets[0] == "paths" else [d[targets[0]]]
    if not isinstance(paths, list) or not paths or not all(isinstance(p, str) for p in paths):
        raise ParameterError(f"{where}.{targets[0]} = {paths!r}: allowed parameter paths (strings)")
    for p in paths:
        if not (p.startswith("nodes.") and p.count(".") >= 2) and not p.startswith("faults.") \
                and p not in SCENARIO_PATHS:
            raise ParameterError(f"{where}: path {p!r}: {closest(p, SCENARIO_PATHS) if p.startswith('scenario') else ''}"
                                 f"allowed 'nodes.<node>.<parameter>', 'faults.<key>' or "
                                 f"{', '.join(SCENARIO_PATHS)}")
    dist = Dist.from_dict(d[how[0]], f"{where}.{how[0]}")
    rot = Dist.from_dict(d["rotation_deg"], f"{where}.rotation_deg") if "rotation_deg" in d else None
    return Dispersion(str(name), tuple(paths), "inertia" if targets[0] == "inertia" else how[0], dist, rot)


WORST_KEYS = ("zero_sum",)


def _worst(path: Path, w, names: set, lines) -> dict:
    """``worst: {zero_sum: [[NAME, ...], ...]}``: groups of dispersions whose values the
    worst-case search keeps summing to zero (a profile's levels: zero net momentum)."""
    if w is None:
        return {}
    where = f"{path}:{lines.get(('worst',), '?')}: 'worst'"
    if not isinstance(w, dict):
        raise ParameterError(f"{where}: allowed a mapping of {', '.join(WORST_KEYS)}")
    check_keys(path, w, WORST_KEYS, ("worst",))
    groups = w.get("zero_sum", [])
    if groups and all(isinstance(g, str) for g in groups):
        groups = [groups]                       # one group, given flat
    if not isinstance(groups, list) or not all(isinstance(g, list) and len(g) >= 2 for g in groups):
        raise ParameterError(f"{where}.zero_sum = {groups!r}: allowed lists of two or more dispersion names")
    seen = set()
    for g in groups:
        for n in g:
            if n not in names:
                raise ParameterError(f"{where}.zero_sum: {closest(n, names)}no dispersion {n!r}")
            if n in seen:
                raise ParameterError(f"{where}.zero_sum: {n!r} is in two groups")
            seen.add(n)
    return {"zero_sum": groups}


def deep(d: dict) -> dict:
    return copy.deepcopy(d)


