"""A case in process: the case's scenario through :func:`marsis_sim.simulate.simulate`,
with the plant the plant node builds from the same parameters, the fault injection and the
plant's command rules the nodes apply, and the controller's in-process factory; then the
same analysis and verdicts as ``marsis sil`` (no ROS imports).

Every dispersed value is recorded as the model applied it, read back from the live objects
(the vehicle's bus inertia and damping, the booms' springs, the wheels, the initial state,
the disturbance profile, the fault plan, the controller's gains), not from the draw.
"""
from __future__ import annotations

import json
import re
import time
from dataclasses import dataclass, field

import numpy as np

from ..params import ParameterError
from .case import DEFAULT_FACTORY, Case, controller_node, load_factory
from .paths import get_in, split_path
from .spec import CampaignSpec


class CaseTimeout(Exception):
    pass


@dataclass
class Prepared:
    """A case ready to step: its checked scenario, plant, inputs and the controller's
    parameters."""

    case: Case
    sc: object
    model: object
    dt: float
    n: int
    node: str | None
    params: dict | None
    profile: object
    injector: object
    gate: object
    initial: object
    prep_s: float                 # wall time of its preparation
    sensing: object = None        # sensors: flown: the sensors node of this case (sensors.loop)
    estimates: list = field(default_factory=list)   # and its flight software's, (valid, q_lvlh_to_body_est) a step

    @property
    def layout(self) -> tuple:
        m = self.model
        return (m.flexible, m.x.size, m.n_wheels, m.substeps, self.dt, self.n, self.node is None,
                self.sensing is None)


def prepare(spec: CampaignSpec, case: Case) -> Prepared:
    """Case ``case``'s plant (what the plant node builds from the same parameters), its
    disturbance profile, fault injection and command gate."""
    from ..command_gate import CommandGate
    from ..scenario.derived import plant_command_topic, plant_parameters
    from ..scenario.model import Scenario
    from ..loop_params import LoopParams
    from ..physics.disturbance import TorqueProfile
    from ..physics.plant_model import PlantModel
    from ..sil.faults import FaultInjector, FaultPlan
    t0 = time.perf_counter()
    sc = Scenario.from_dict(case.scenario, spec.scenario_path)
    model = PlantModel(plant_parameters(sc))
    dt, n = sc.step_s, int(round(sc.duration_s / sc.step_s))
    model.prepare(dt)                       # its stage matrices (a new vehicle's cost, counted here)
    node = controller_node(case.scenario)
    profile = TorqueProfile.from_dict(sc.merged["disturbance"]) if "disturbance" in sc.merged else None
    injector = None
    if sc.faults:
        injector = FaultInjector(FaultPlan.from_dict({k: v for k, v in sc.faults.items() if k != "wheel_failure"}))
    gate = CommandGate.from_loop(LoopParams.from_dict(sc.merged["plant"]), model.n_wheels,
                                 model.wheels.max_torque_nm, plant_command_topic(sc)) if node is not None else None
    params, sensing = (sc.merged[node] if node else None), None
    if node == "adcs":
        from ..scenario.derived import flight_software_parameters
        params = flight_software_parameters(sc)
    if sc.sensors == "flown":
        from ..sensors.loop import FlownSensing
        sp = sc.merged["sensors"]
        sensing = FlownSensing(sp, dt, sp["orbit"]["mars_radius_m"], sc.epoch_ns())
    return Prepared(case, sc, model, dt, n, node, params, profile, injector, gate,
                    model.outputs(), time.perf_counter() - t0, sensing)


def batch_controller(spec: CampaignSpec, cases: list[Prepared], factories: dict):
    """``(step(batch outputs) -> torques (B, N), applied parameters per case)`` of the
    campaign's controller factory: its ``batch`` form when it has one, else its single form
    case by case."""
    ref = spec.controller or DEFAULT_FACTORY
    if ref not in factories:
        factories[ref] = load_factory(ref, spec.path.parent)
    factory = factories[ref]
    dt = cases[0].dt
    if cases[0].sensing is not None:          # sensors: flown: each case its sensors and its estimator
        if not hasattr(factory, "flown"):
            raise ParameterError(f"campaign.controller {ref}: the scenario flies the sensors (sensors: flown), and "
                                 f"this factory has no flown form (a .flown(parameters, step_s) taking the "
                                 f"sensors' readings, as marsis_adcs.inprocess:controller has)")
        steps = [factory.flown(p.params, dt) for p in cases]

        def flown(bo):
            answers = []
            for b, (s, p) in enumerate(zip(steps, cases)):
                answers.append(s(p.sensing.inputs(bo.case(b))))
                e = getattr(s, "estimate", None)          # the estimate, as the node publishes it
                ok = e is not None and e.valid
                p.estimates.append((True, e.q_lvlh_to_body_est) if ok else (False, np.zeros(4)))
            return stacked(answers)
        flown.case_events = lambda b: getattr(steps[b], "events", [])
        return flown, [getattr(s, "applied", {}) for s in steps]
    if hasattr(factory, "batch"):
        step = factory.batch([p.params for p in cases], dt)
        singles = getattr(step, "singles", None)        # (a software with state of its own per case)
        if singles is not None:
            step.case_events = lambda b: getattr(singles[b], "events", [])
        return step, list(getattr(step, "applied", [{}] * len(cases)))
    steps = [factory(p.params, dt) for p in cases]

    def each(bo):
        return stacked([s(bo.case(b)) for b, s in enumerate(steps)])
    each.case_events = lambda b: getattr(steps[b], "events", [])
    return each, [getattr(s, "applied", {}) for s in steps]


def stacked(answers: list):
    """Single controllers' answers as a batch's: the motor torques (B, N), or with thrusters
    ``(torques, on-times (B, thrusters))`` (a controller answers ``(torques, on-times)``)."""
    tuples = [isinstance(a, tuple) for a in answers]
    if any(tuples) and not all(tuples):
        raise ParameterError("a batch of cases some with thrusters and some without: run them as two campaigns")
    if tuples and tuples[0]:
        return (np.stack([np.asarray(a[0], dtype=float) for a in answers]),
                np.stack([np.asarray(a[1], dtype=float) for a in answers]))
    return np.stack([np.asarray(a, dtype=float) for a in answers])


def step_batch(spec: CampaignSpec, cases: list[Prepared], deadline: float | None = None,
               factories: dict | None = None) -> tuple[list, list, float]:
    """Cases of one layout stepped together (:func:`~..marsis_sim.simulate.simulate_batch`):
    their trajectories, the parameters their controller applied, and each case's share of the
    stepping's wall time [s]."""
    from ..simulate import simulate_batch
    factories = {} if factories is None else factories
    p0 = cases[0]
    step, applied = (None, [{}] * len(cases)) if p0.node is None else batch_controller(spec, cases, factories)

    def check(k):
        if deadline is not None and time.monotonic() > deadline:
            raise CaseTimeout(f"the case took longer than case_timeout_s = {spec.case_timeout_s:g} s "
                              f"(at step {k} of {p0.n})")
    t_run = time.perf_counter()
    trs = simulate_batch([p.model for p in cases], p0.dt, p0.n, step, [p.profile for p in cases],
                         [p.injector for p in cases], [p.gate for p in cases], check)
    return trs, applied, (time.perf_counter() - t_run) / len(cases)


def case_series(p: Prepared, tr):
    """A stepped case's :class:`~..analysis.run_metrics.RunSeries` (with the flight software's
    estimates, when it flew the sensors), as its bag would give it."""
    from ..analysis.run_metrics import estimated_euler, series_from_trajectory
    from ..bag import run_record
    from ..scenario.derived import run_plan
    plan = run_plan(p.sc)
    run = run_record.completed(plan) if not tr.stopped else {
        **plan, "end": "node_failed", "recorded_steps": len(tr.t_s) - 1,
        "end_detail": f"node 'plant' exited with status 4: {tr.stopped}"}
    series = series_from_trajectory(tr, p.model.wheel_names, p.initial.boom_names, run)
    if p.estimates:
        ok = np.array([v for v, _ in p.estimates])
        q = np.array([x for _, x in p.estimates])
        series.euler_est_rad = estimated_euler(np.arange(len(ok)), ok, q, np.arange(len(tr.t_s)))
    return series


def run_batch(spec: CampaignSpec, cases: list[Prepared], deadline: float | None = None,
              factories: dict | None = None) -> list[dict]:
    """The rows of cases of one layout, stepped together (:func:`step_batch`): each case's row
    is the one it has alone."""
    from ..analysis.run_metrics import analyze
    from ..scenario.derived import wheel_capacity_nms
    from ..sil.requirements import evaluate, load_requirements, thresholds
    trs, applied, share = step_batch(spec, cases, deadline, factories)
    req = load_requirements(spec.requirements_path)
    rows = []
    for p, tr, ap in zip(cases, trs, applied):
        t_row = time.perf_counter()
        series = case_series(p, tr)
        metrics = analyze(series, thresholds(req))
        verdicts = evaluate(req, metrics, wheel_capacity_nms(p.sc))
        row = {"case": p.case.id, "status": "ok", "reason": "", "passed": all(v.passed for v in verdicts)}
        row.update({f"draw.{k}": v for k, v in p.case.draws.items()})
        row.update(applied_values(spec, p.sc, p.model, p.initial, ap, p.profile, p.injector, p.sensing))
        row.update(metric_columns(metrics))
        row.update(verdict_columns(verdicts))
        row["metrics_json"] = json.dumps(metrics, default=_json_default)
        t_end = time.perf_counter()
        row["wall_s"] = p.prep_s + share + (t_end - t_row)
        row["time.prep_s"], row["time.step_s"], row["time.analysis_s"] = p.prep_s, share, t_end - t_row
        rows.append(row)
    return rows


def run_case(spec: CampaignSpec, case: Case, deadline: float | None = None, factories: dict | None = None) -> dict:
    """The row of one case (see :mod:`.store` for its columns): a batch of one."""
    return run_batch(spec, [prepare(spec, case)], deadline, factories)[0]


def _json_default(x):
    if isinstance(x, (np.floating, np.integer)):
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    raise TypeError(type(x))


#: the metrics that are groups of numbers, or None when a run has none
GROUPS = ("oscillation", "realtime")


def metric_columns(m: dict) -> dict:
    """Every number of the metrics as a column ``m.<path>`` (events and thresholds left out;
    a metric that is not evaluable is NaN, ``not_evaluable`` holds why). A group that a run
    does not have (no oscillation to fit on an axis, no real-time figures in lock step) gives
    no column of its own: its numbers are NaN where another case has them."""
    out = {}

    def walk(d, prefix):
        for k, v in d.items():
            path = f"{prefix}.{k}"
            if v is None and k in GROUPS:
                continue
            if isinstance(v, dict):
                walk(v, path)
            elif isinstance(v, bool):
                out[path] = v
            elif isinstance(v, (int, float)) or v is None:
                out[path] = float("nan") if v is None else float(v)
    walk({k: v for k, v in m.items() if k in ("duration_s", "steps", "axes", "wheels", "booms", "realtime")}, "m")
    for key, ix in m.get("pointing", {}).get("indices", {}).items():
        for f in ("level_arcsec", "largest_arcsec", "independent_samples"):
            out[f"m.pointing.{key}.{f}"] = float("nan") if ix.get(f) is None else float(ix[f])
    for name, w in m["wheels"].items():
        ev = w["saturation_events"]
        out[f"m.wheels.{name}.saturated_s"] = float("nan") if ev is None else float(sum(e["duration_s"] for e in ev))
    out["m.not_evaluable"] = json.dumps(m["not_evaluable"])
    out["m.run.end"] = m["run"]["end"]
    return out


def verdict_columns(verdicts) -> dict:
    """Per requirement: ``req.<name>.passed``, ``.measured``, ``.limit``, ``.margin`` (in the
    requirement's unit, positive when it passes; NaN when not evaluable), ``.sense`` (``max``:
    the limit is a maximum, ``min``: a minimum) and ``.unit``."""
    out = {}
    for v in verdicts:
        k = f"req.{v.requirement}"
        out[f"{k}.passed"] = bool(v.passed)
        out[f"{k}.measured"] = float("nan") if v.measured is None else float(v.measured)
        out[f"{k}.limit"] = float(v.limit)
        out[f"{k}.margin"] = v.margin()
        out[f"{k}.sense"] = v.sense
        if v.unit:                     # (a yes/no requirement has none)
            out[f"{k}.unit"] = v.unit
    return out


# ---- the values as applied ------------------------------------------------------------------
def _vehicle(model):
    return getattr(model.sc, "vehicle", None)


def _plant_readback(path: str, model, initial):
    """The plant's value of a parameter path (``a.b.c``), read from the live model; None
    when no reader is known for it."""
    v = _vehicle(model)
    rules = [
        (r"vehicle\.bus\.inertia_kgm2", lambda m: v.params.bus_inertia_kgm2.ravel().tolist()),
        (r"vehicle\.bus\.mass_kg", lambda m: v.params.bus_mass_kg),
        (r"vehicle\.bus\.com_m", lambda m: v.params.bus_com_bus_m.tolist()),
        (r"vehicle\.damping_ratio", lambda m: model.sc.zeta),
        (r"spacecraft\.inertia_kgm2", lambda m: (model.inertia_kgm2.ravel().tolist() if v is None else None)),
        (r"booms\.(\w+)\.root\.k_about_([xyz])_nm_per_rad",
         lambda m: getattr(v.params.booms[m[1]].root, f"about_{m[2]}")),
        (r"booms\.(\w+)\.hinge\.k_about_([xy])_nm_per_rad",
         lambda m: getattr(v.params.booms[m[1]].hinge, f"about_{m[2]}")),
        (r"booms\.(\w+)\.hinge\.z_over_y_ratio",
         lambda m: v.params.booms[m[1]].hinge.about_z / v.params.booms[m[1]].hinge.about_y),
        (r"booms\.(\w+)\.hinge\.mass_kg", lambda m: v.params.booms[m[1]].hinge_mass_kg),
        (r"booms\.(\w+)\.tip_mass_kg", lambda m: v.params.booms[m[1]].tip_mass_kg),
        (r"booms\.(\w+)\.EI_nm2", lambda m: v.params.booms[m[1]].section.EI_y_nm2),
        (r"booms\.(\w+)\.mass_per_length_kg_m", lambda m: v.params.booms[m[1]].section.mass_per_length_kg_m),
        (r"wheels\.(max_torque_nm|max_momentum_nms|spin_inertia_kgm2)", lambda m: getattr(model.wheels, m[1])),
        (r"plant\.initial\.euler_lvlh_to_body_deg", lambda m: np.rad2deg(initial.euler_rad).tolist()),
        (r"plant\.initial\.omega_body_lvlh_rad_s", lambda m: initial.omega_body_lvlh_rad_s.tolist()),
        (r"plant\.initial\.wheel_speed_rad_s", lambda m: initial.wheel_speed_rad_s.tolist()),
        (r"plant\.t_start_s", lambda m: model.t0),
        (r"plant\.substeps", lambda m: model.substeps),
        (r"plant\.gravity_gradient", lambda m: model.gravity_gradient),
    ]
    for pat, get in rules:
        m = re.fullmatch(pat, path)
        if m and (v is not None or not pat.startswith(("vehicle", "booms"))):
            return get(m)
    return None


def _sensors_readback(keys: tuple, suite):
    """A sensor figure as the built model holds it (``gyros.<figure>``, ``star_trackers.<name>.
    <figure>``, ``sun_sensors.<name>.<figure>``); None where the model keeps it under another
    name or unit (a field of view in degrees: read as given)."""
    if keys[0] == "gyros" and len(keys) == 2:
        p = suite.gyro.p
    elif keys[0] in ("star_trackers", "sun_sensors") and len(keys) == 3:
        group = suite.trackers if keys[0] == "star_trackers" else suite.suns
        p = next((x.p for x in group if x.p.name == keys[1]), None)
    else:
        return None
    v = getattr(p, keys[-1], None) if p is not None else None
    return v.tolist() if isinstance(v, np.ndarray) else v


def _profile_readback(path: str, profile):
    m = re.fullmatch(r"profile\.(amplitude_nm|start_s|pulse_s|frequency_hz|cycles|kind|route|axis_body)", path)
    if not m or profile is None:
        return None
    x = getattr(profile, m[1])
    return x.tolist() if isinstance(x, np.ndarray) else x


_FAULTS = {"seed": "seed", "command_delay_steps": "delay_steps", "command_drop.probability": "drop_probability",
           "command_corrupt.value": "corrupt_value", "command_corrupt.wheel": "corrupt_wheel",
           "sensor.attitude_noise_rad": "attitude_noise_rad", "sensor.attitude_bias_rad": "attitude_bias_rad",
           "sensor.rate_noise_rad_s": "rate_noise_rad_s", "sensor.rate_bias_rad_s": "rate_bias_rad_s"}


def _fault_readback(path: str, model, injector):
    if path.startswith("wheel_failure."):
        wf = model.wheel_failure
        return None if wf is None else {"wheel_failure.wheel": wf.name, "wheel_failure.from_s": wf.from_s,
                                        "wheel_failure.kind": wf.kind}.get(path)
    attr = _FAULTS.get(path)
    if attr is None or injector is None:
        return None
    x = getattr(injector.plan, attr)
    return x.tolist() if isinstance(x, np.ndarray) else x


def applied_values(spec: CampaignSpec, sc, model, initial, ctrl_applied: dict, profile, injector,
                   sensing=None) -> dict:
    """``applied.<dispersion>.<path>`` for every dispersed path: the value the model uses (an
    inertia as its six distinct elements; a sensor's figure as its model holds it)."""
    out = {}
    ctrl = controller_node({"nodes": sc.nodes})
    for d in spec.dispersions:
        for p in d.paths:
            keys, idx = split_path(p)
            rel = ".".join(keys[2:]) if keys[0] == "nodes" else ".".join(keys[1:])
            if keys[0] == "scenario":
                v = {"duration_s": sc.duration_s}[keys[1]]
            elif keys[0] == "nodes" and keys[1] == "plant":
                v = _plant_readback(rel, model, initial)
            elif keys[0] == "nodes" and keys[1] == "disturbance":
                v = _profile_readback(rel, profile)
            elif keys[0] == "nodes" and keys[1] == ctrl:
                v = (ctrl_applied or {}).get(rel)
            elif keys[0] == "nodes" and keys[1] == "sensors" and sensing is not None:
                v = _sensors_readback(keys[2:], sensing.suite)
            elif keys[0] == "faults":
                v = _fault_readback(rel, model, injector)
            else:
                v = None
            if v is None:                                   # no reader: as the node is given it
                v = get_in(sc.merged[keys[1]], keys[2:]) if keys[0] == "nodes" else get_in(sc.faults, keys[1:])
            if idx is not None:
                v = v[idx]
            col = f"applied.{d.name}.{p}"
            if d.how == "inertia":
                J = np.asarray(v, dtype=float).reshape(3, 3)
                for (i, j), name in zip(((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)),
                                        ("xx", "yy", "zz", "xy", "xz", "yz")):
                    out[f"applied.{d.name}.J{name}"] = float(J[i, j])
            elif isinstance(v, (list, tuple)):
                raise ParameterError(f"dispersion {d.name}: {p} holds a list: name one element, e.g. {p}[0]")
            else:
                out[col] = v
    return out
