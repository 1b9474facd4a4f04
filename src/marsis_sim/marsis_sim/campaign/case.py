"""One case of a campaign: its draws applied to the base scenario, the whole spec's pre-flight,
and the values as the model applied them (no ROS imports).

A case is a scenario: the base scenario with the dispersed parameters as node overrides and
fault keys. Both tiers run exactly that scenario: the in-process loop from its checked
parameters, the ROS tier as a file for ``marsis launch`` (``marsis campaign rerun``), so that a
case replays in either.
"""
from __future__ import annotations

import copy
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING
from pathlib import Path

import numpy as np

from ..params import ParameterError
from .dists import UNBOUNDED_SIGMAS, case_rng
from .paths import get_in, set_in, split_path

if TYPE_CHECKING:                          # (annotations only: the spec is above the cases)
    from .spec import CampaignSpec, Dispersion

CONTROLLER_NODES = ("adcs", "controller")
DEFAULT_FACTORY = "marsis_adcs.inprocess:controller"


@dataclass
class Case:
    id: int
    draws: dict                 # dimension -> the number drawn
    scenario: dict              # the case's scenario mapping


def base_scenario(spec: CampaignSpec):
    """The base scenario, checked (its nodes' merged parameters in ``.merged``)."""
    from ..scenario.model import Scenario
    return Scenario.from_dict(_absolute(spec, spec.scenario), spec.scenario_path)


def _absolute(spec: CampaignSpec, d: dict) -> dict:
    d = copy.deepcopy(d)
    d["params_dir"] = str((spec.scenario_path.parent / d.get("params_dir", "../config")).resolve())
    return d


def controller_node(scenario: dict) -> str | None:
    return next((n for n in CONTROLLER_NODES if n in scenario.get("nodes", {})), None)


def case_name(spec: CampaignSpec, case_id: int) -> str:
    return f"{spec.name}_case_{case_id:05d}"


def build(spec: CampaignSpec, case_id: int, base=None, draws: dict | None = None) -> Case:
    """Case ``case_id``: its draws (or ``draws`` given, e.g. a worst-case search's point) as
    overrides and faults of the base scenario."""
    base = base or base_scenario(spec)
    draws = spec.draws(case_id) if draws is None else draws
    d = _absolute(spec, spec.scenario)
    d["name"] = case_name(spec, case_id)
    for disp in spec.dispersions:
        for p in disp.paths:
            _apply(d, base, disp, p, draws)
    if d.get("faults") and not any(p == "faults.seed" for disp in spec.dispersions for p in disp.paths):
        d["faults"]["seed"] = fault_seed(spec.seed, case_id)     # each case its own noise and drops
    if "sensors" in d.get("nodes", {}) and "sensors" in base.merged:
        dispersed = {p for disp in spec.dispersions for p in disp.paths}
        over = d["nodes"]["sensors"].setdefault("overrides", {})
        for keys in sensor_seed_paths(base.merged["sensors"]):   # each case its own sensor noise
            path = "nodes.sensors." + ".".join(keys)
            if path not in dispersed:
                set_in(over, keys, int(case_rng(spec.seed, case_id, path).integers(0, 2**31 - 1)))
    return Case(case_id, draws, d)


def sensor_seed_paths(sensors: dict) -> list[tuple[str, ...]]:
    """The seeds of a sensors node's parameters (the gyros', each star tracker's and sun
    sensor's), as key paths."""
    out = [("gyros", "seed")] if isinstance(sensors.get("gyros"), dict) else []
    for group in ("star_trackers", "sun_sensors"):
        for name, v in sorted((sensors.get(group) or {}).items()):
            if isinstance(v, dict) and "seed" in v:
                out.append((group, name, "seed"))
    return out


def fault_seed(seed: int, case_id: int) -> int:
    """The seed of case ``case_id``'s fault draws (from its own SeedSequence stream)."""
    return int(case_rng(seed, case_id, "faults.seed").integers(0, 2**32 - 1))


def dispersed_value(disp: Dispersion, base_value, draws: dict):
    """The value a dispersion gives a parameter whose base value is ``base_value``."""
    if disp.how == "inertia":
        return inertia_tensor(base_value, [draws[f"{disp.name}.scale[{i}]"] for i in range(3)],
                              [draws[f"{disp.name}.rotation[{i}]"] for i in range(3)] if disp.rotation else None)
    x = draws[disp.name]
    if disp.how == "scale":
        x = float(base_value) * float(x)
    if isinstance(base_value, int) and not isinstance(base_value, bool) and isinstance(x, float):
        x = int(round(x))                       # an integer parameter stays an integer
    return x


def _apply(d: dict, base, disp: Dispersion, p: str, draws: dict) -> None:
    keys, idx = split_path(p)
    if keys[0] == "scenario":
        d[keys[1]] = dispersed_value(disp, d[keys[1]], draws)
        return
    if keys[0] == "nodes":
        node, par = keys[1], keys[2:]
        over = d["nodes"][node].setdefault("overrides", {})
        current = _lookup(over, par)
        full = current if current is not None else copy.deepcopy(get_in(base.merged[node], par))
        if idx is None:
            set_in(over, par, dispersed_value(disp, full, draws))
        else:
            full[idx] = dispersed_value(disp, full[idx], draws)
            set_in(over, par, full)
    else:
        faults = d.setdefault("faults", {}) or {}
        d["faults"] = faults
        par = keys[1:]
        if idx is None:
            set_in(faults, par, dispersed_value(disp, _lookup(faults, par), draws))
        else:
            vec = list(_lookup(faults, par) or [0.0, 0.0, 0.0])
            vec[idx] = dispersed_value(disp, vec[idx], draws)
            set_in(faults, par, vec)


def _lookup(d: dict, keys: tuple):
    node = d
    for k in keys:
        if not isinstance(node, dict) or k not in node:
            return None
        node = node[k]
    return node


def inertia_tensor(base9, scales, rotations_deg=None) -> list[float]:
    """The 9 numbers of a dispersed inertia: the base tensor's principal moments times
    ``scales``, its principal axes turned by the small rotations (deg, about body x, y, z)."""
    from scipy.spatial.transform import Rotation
    J = np.asarray(base9, dtype=float).reshape(3, 3)
    lam, V = np.linalg.eigh(0.5 * (J + J.T))
    lam = lam * np.asarray(scales, dtype=float)
    R = Rotation.from_rotvec(np.deg2rad(rotations_deg)).as_matrix() if rotations_deg is not None else np.eye(3)
    Jn = R @ V @ np.diag(lam) @ V.T @ R.T
    return [float(x) for x in (0.5 * (Jn + Jn.T)).ravel()]


# ---- the pre-flight -----------------------------------------------------------------------
def preflight(spec: CampaignSpec) -> None:
    """The whole spec, before any case runs: every path is a parameter its node reads (or a
    fault key), every value it can take is accepted by the node's own checks (the dispersions
    at their low and at their high bounds, and case 0), the requirements and the controller
    load. ParameterError naming the spec's key and line."""
    from ..sil.faults import FAULT_KEYS
    from ..sil.requirements import load_requirements
    where = f"{spec.path}"
    base = base_scenario(spec)
    load_requirements(spec.requirements_path)
    from ..keycheck import closest, key_lines
    lines = key_lines(spec.path)
    for disp in spec.dispersions:
        at = f"{spec.path}:{lines.get(('dispersions', disp.name), '?')}: dispersions.{disp.name}"
        for p in disp.paths:
            keys, idx = split_path(p)
            if keys[0] == "scenario":
                continue                            # (the bounds' cases below check its values)
            if keys[0] == "nodes":
                node = keys[1]
                if node not in base.merged:
                    raise ParameterError(f"{at}: path {p!r}: the scenario runs no node {node!r} "
                                         f"({closest(node, base.merged)}nodes: {', '.join(base.merged)})")
                _check_reads(at, p, base.merged[node], keys[2:], idx, f"node '{node}'")
                value = get_in(base.merged[node], keys[2:])
                value = value if idx is None else value[idx]
                if disp.how in ("scale", "inertia") and (isinstance(value, bool) or not isinstance(value, (int, float, list))):
                    raise ParameterError(f"{at}: path {p!r} holds {value!r}: only a number can be scaled")
                if disp.how == "inertia":
                    _check_inertia_box(at, value, disp)
            else:
                if len(keys) < 2 or keys[1] not in FAULT_KEYS:
                    raise ParameterError(f"{at}: path {p!r}: {closest(keys[1] if len(keys) > 1 else '', FAULT_KEYS)}"
                                         f"fault keys: {', '.join(FAULT_KEYS)}")
                if disp.how != "value":
                    raise ParameterError(f"{at}: path {p!r}: a fault has no base value to scale: give 'value'")
                if idx is not None:
                    have = _lookup(spec.scenario.get("faults") or {}, keys[1:])
                    n = len(have) if isinstance(have, list) else 3       # a fault vector: 3 components
                    if not 0 <= idx < n:
                        raise ParameterError(f"{at}: path {p!r}: '{'.'.join(keys)}' has {n} components: "
                                             f"allowed [0] to [{n - 1}]")
    if spec.controller_command is not None and spec.tier == "inprocess" and spec.controller is None:
        raise ParameterError(f"{where}: 'campaign.controller_command' runs in the ros tier only: in process, "
                             f"'campaign.controller' names the same controller's Python factory")
    factory = spec.controller or (DEFAULT_FACTORY if "adcs" in base.merged else None)
    if spec.tier == "inprocess" and controller_node(spec.scenario) and factory is None:
        raise ParameterError(f"{where}: the scenario runs a 'controller' node: 'campaign.controller' must name its "
                             f"in-process factory (module:function)")
    if spec.tier == "inprocess" and factory:
        try:
            load_factory(factory, spec.path.parent)
        except ParameterError as exc:
            raise ParameterError(f"{spec.path}:{lines.get(('campaign', 'controller'), '?')}: {exc}") from None
    # the bounded ones at their ends (the normals at their middle: their far values below, each
    # with its own message), so that a refused end is said of its own dispersion
    for label, pick in (("low", 0), ("high", 1)):
        draws = {dim: _bound(d, dim, pick) for d in spec.dispersions for dim in d.dims}
        _check_case(spec, base, draws, f"the dispersions at the {label} end of what they can draw")
    _check_case(spec, base, None, "case 0")
    for disp in spec.dispersions:             # an unbounded one, alone at its far values
        at = f"{spec.path}:{lines.get(('dispersions', disp.name), '?')}: dispersions.{disp.name}"
        for dim in disp.dims:
            dist = disp.dist_of(dim)
            if dist.kind != "normal":
                continue
            for sgn in (-1.0, 1.0):
                far = dist.a + sgn * UNBOUNDED_SIGMAS * dist.b
                draws = {k: _bound(d, k, None) for d in spec.dispersions for k in d.dims} | {dim: far}
                try:
                    _check_case(spec, base, draws, "")
                except ParameterError as exc:
                    raise ParameterError(f"{at}: a normal distribution can draw any value, and {far:g} (mean "
                                         f"{'+' if sgn > 0 else '-'} {UNBOUNDED_SIGMAS:g} sigma) is refused: "
                                         f"{str(exc).split(': ', 2)[-1]}; give a truncnormal with low and high "
                                         f"inside the allowed range") from None


def _bound(d: Dispersion, dim: str, pick: int | None):
    """A value the dispersion can draw: the low (0) or high (1) end of its support, or None: its
    middle. A normal has no ends: its middle always (its far values have a check of their own)."""
    dist = d.dist_of(dim)
    if dist.kind == "choice":
        return dist.values[0 if pick in (0, None) else -1]
    if dist.kind == "fixed":
        return dist.a
    if pick is None or dist.kind == "normal":
        return dist.ppf(0.5)
    return dist.support()[pick]


def _check_case(spec: CampaignSpec, base, draws, label: str) -> None:
    from ..scenario.model import Scenario
    try:
        case = build(spec, 0, base, draws)
        Scenario.from_dict(case.scenario, spec.scenario_path)
    except ParameterError as exc:
        raise ParameterError(f"{spec.path}: {label}: {exc}") from None


def _check_reads(at: str, p: str, params: dict, keys: tuple, idx, who: str) -> None:
    from ..keycheck import closest
    node = params
    for i, k in enumerate(keys):
        if not isinstance(node, dict) or k not in node:
            known = list(node) if isinstance(node, dict) else []
            raise ParameterError(f"{at}: path {p!r}: {who} reads no parameter "
                                 f"'{'.'.join(keys[:i + 1])}' ({closest(k, known)}known here: "
                                 f"{', '.join(map(str, known[:12])) or 'none'})")
        node = node[k]
    if idx is not None and not (isinstance(node, list) and 0 <= idx < len(node)):
        raise ParameterError(f"{at}: path {p!r}: '{'.'.join(keys)}' is not a list with an element [{idx}]")


def _check_inertia_box(at: str, base9, disp: Dispersion) -> None:
    """Every tensor the scale box allows is valid: the triangle inequalities are linear in
    the principal moments, so they hold in the box when they hold at its corners."""
    if not (isinstance(base9, list) and len(base9) == 9):
        raise ParameterError(f"{at}: an inertia dispersion needs a 9-number inertia, got {base9!r}")
    lo, hi = disp.dist.bounds()
    if lo <= 0:
        raise ParameterError(f"{at}.scale: the scale must stay above 0 (its low bound is {lo:g})")
    J = np.asarray(base9, dtype=float).reshape(3, 3)
    lam = np.linalg.eigvalsh(0.5 * (J + J.T))
    for c in range(8):
        m = lam * np.array([hi if c >> i & 1 else lo for i in range(3)])
        if np.any(m <= 0) or m.sum() - 2 * m.max() < -1e-9 * m.max():
            raise ParameterError(f"{at}: the scale box [{lo:g}, {hi:g}] allows principal moments {m.round(3).tolist()} "
                                 f"that break the triangle inequality (no rigid body has them)")


def load_factory(ref: str, base_dir: Path):
    """A controller factory ``module:function`` or ``file.py:function`` (relative to
    ``base_dir``); ParameterError naming it when it cannot be loaded."""
    import importlib
    import importlib.util
    mod, _, fn = ref.rpartition(":")
    try:
        if mod.endswith(".py"):
            f = (base_dir / mod).resolve()
            s = importlib.util.spec_from_file_location(f.stem, f)
            if s is None or not f.is_file():
                raise ImportError(f"no file {f}")
            m = importlib.util.module_from_spec(s)
            s.loader.exec_module(m)
        else:
            m = importlib.import_module(mod)
        factory = getattr(m, fn)
    except (ImportError, AttributeError, SyntaxError) as exc:
        raise ParameterError(f"campaign.controller = {ref!r}: cannot be loaded ({type(exc).__name__}: {exc})") from None
    if not callable(factory):
        raise ParameterError(f"campaign.controller = {ref!r}: not a function")
    return factory


def finite(x) -> float:
    try:
        v = float(x)
    except (TypeError, ValueError):
        return math.nan
    return v
