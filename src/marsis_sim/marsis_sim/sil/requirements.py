"""Requirements of a software-in-the-loop run and their verdicts (no ROS imports).

A requirements file (``ros_ws/requirements/*.yaml``) holds one mapping ``requirements:``
whose keys are below; every key is optional and an unknown one is an error naming the
closest known key, the file and the line. :func:`evaluate` checks a run's metrics
(:func:`marsis_sim.analysis.run_metrics.analyze`) and always adds "commands valid" (no
command rejected by the plant).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from ..params import ParameterError, check_number, config_dir, load_yaml

KEYS = ("max_pointing_error_deg", "settling", "min_oscillation_damping", "min_wheel_momentum_margin",
        "no_torque_saturation",
        "no_momentum_saturation", "max_boom_tip_deflection_m", "realtime", "pointing", "fdir", "safe_mode")
#: ``fdir:`` keys: the injected wheel failure isolated within max_detection_s (a run with no
#: failure cannot show it: not evaluable), and no isolation of a wheel that had not failed
FDIR_KEYS = ("max_detection_s", "no_false_alarm")
AXES = ("roll", "pitch", "yaw")
DEFAULT = "paper_closed_loop.yaml"
#: the two settling definitions, by the key that gives the size: the metric each is judged by
SETTLING_KINDS = ("band_deg", "peak_to_peak_deg")
SETTLING_METRIC = {"band_deg": "settling_band_s", "peak_to_peak_deg": "settling_p2p_s"}


def requirements_dir() -> Path:
    return config_dir().parent / "requirements"


@dataclass
class Verdict:
    requirement: str
    measured: float | None          # None: not evaluable (``detail`` says why)
    limit: float
    unit: str
    passed: bool
    detail: str = ""
    sense: str = "max"              # the limit is a maximum (max) or a minimum (min)

    def margin(self) -> float:
        """How far inside its limit the measured value is, in the requirement's unit (positive
        when it passes; NaN when not evaluable)."""
        if self.measured is None or (isinstance(self.measured, float) and math.isnan(self.measured)):
            return float("nan")
        if isinstance(self.limit, float) and math.isnan(self.limit):        # run completed: a flag
            return 0.0 if self.passed else -1.0
        d = float(self.limit) - float(self.measured)
        return d if self.sense == "max" else -d

    def line(self) -> str:
        m = "not evaluable" if self.measured is None or (isinstance(self.measured, float) and math.isnan(self.measured)) \
            else f"{self.measured:.6g}"
        unit = "" if self.measured is None else self.unit
        detail = self.detail.removeprefix("not evaluable: ") if self.measured is None else self.detail
        return (f"{'PASS' if self.passed else 'FAIL'}  {self.requirement:<46} measured {m:>13} {unit:<4} "
                f"limit {self.limit:g} {self.unit}{'  (' + detail + ')' if detail else ''}")


def _number(path, d, key, where, lo=0.0, hi=1e9):
    return check_number(d[key], f"{path}: requirements.{where}{key}", lo, hi)


def load_requirements(path: str | Path | None = None) -> dict:
    """The validated requirements of ``path`` (default: the paper's closed loop)."""
    from ..keycheck import check_keys as _check_keys
    path = Path(path) if path else requirements_dir() / DEFAULT
    if not path.is_file():
        alt = requirements_dir() / str(path)
        if not alt.is_file():
            raise ParameterError(f"{path}: no such requirements file")
        path = alt
    doc = load_yaml(path, "requirements file")
    if not isinstance(doc, dict) or not isinstance(doc.get("requirements"), dict):
        raise ParameterError(f"{path}: a requirements file holds one mapping 'requirements:'")
    _check_keys(path, doc, ("requirements",))
    r = doc["requirements"]
    _check_keys(path, r, KEYS, ("requirements",))
    if "max_pointing_error_deg" in r:
        _check_keys(path, r["max_pointing_error_deg"], AXES, ("requirements", "max_pointing_error_deg"))
        for ax in r["max_pointing_error_deg"]:
            _number(path, r["max_pointing_error_deg"], ax, "max_pointing_error_deg.", 0.0, 180.0)
    if "settling" in r:
        s = r["settling"]
        _check_keys(path, s, ("axis", *SETTLING_KINDS, "max_s"), ("requirements", "settling"))
        if s.get("axis") not in AXES:
            raise ParameterError(f"{path}: requirements.settling.axis = {s.get('axis')!r}: allowed {', '.join(AXES)}")
        kinds = [k for k in SETTLING_KINDS if k in s]
        if len(kinds) != 1:
            raise ParameterError(f"{path}: requirements.settling: give one of {' or '.join(SETTLING_KINDS)} "
                                 f"(band_deg: |error| within a band about zero; peak_to_peak_deg: peak to "
                                 f"peak over a period of the oscillation), got {kinds or 'neither'}")
        _number(path, s, kinds[0], "settling.", 0.0, 180.0)
        _number(path, s, "max_s", "settling.", 0.0, 1e7)
    if "min_oscillation_damping" in r:
        o = r["min_oscillation_damping"]
        _check_keys(path, o, ("axis", "ratio"), ("requirements", "min_oscillation_damping"))
        if o.get("axis") not in AXES:
            raise ParameterError(f"{path}: requirements.min_oscillation_damping.axis = {o.get('axis')!r}: "
                                 f"allowed {', '.join(AXES)}")
        _number(path, o, "ratio", "min_oscillation_damping.", 0.0, 1.0)
    if "min_wheel_momentum_margin" in r:
        _number(path, r, "min_wheel_momentum_margin", "", 0.0, 1.0)
    for k in ("no_torque_saturation", "no_momentum_saturation"):
        if k in r and not isinstance(r[k], bool):
            raise ParameterError(f"{path}: requirements.{k} = {r[k]!r}: allowed true or false")
    if "max_boom_tip_deflection_m" in r:
        _number(path, r, "max_boom_tip_deflection_m", "", 0.0, 100.0)
    if "realtime" in r:
        _check_keys(path, r["realtime"], ("max_command_latency_s", "max_missed_steps"), ("requirements", "realtime"))
        for k in r["realtime"]:
            _number(path, r["realtime"], k, "realtime.", 0.0, 1e9)
    if "fdir" in r:
        _check_keys(path, r["fdir"], FDIR_KEYS, ("requirements", "fdir"))
        if "max_detection_s" in r["fdir"]:
            _number(path, r["fdir"], "max_detection_s", "fdir.", 0.0, 1e7)
        if not isinstance(r["fdir"].get("no_false_alarm", True), bool):
            raise ParameterError(f"{path}: requirements.fdir.no_false_alarm = {r['fdir']['no_false_alarm']!r}: "
                                 f"allowed true or false")
    if "safe_mode" in r:
        _check_keys(path, r["safe_mode"], ("max_acquisition_s",), ("requirements", "safe_mode"))
        _number(path, r["safe_mode"], "max_acquisition_s", "safe_mode.", 0.0, 1e7)
    if "pointing" in r:
        r = dict(r, pointing=pointing_specs(path, r["pointing"]))
    return r


def pointing_specs(path, items) -> tuple:
    """A requirements file's ``pointing:`` list as :class:`~marsis_sim.analysis.pointing_run.PointingSpec`
    (each with its bound, ``max_arcsec``), one line naming the key when one is wrong."""
    from ..analysis.pointing_run import spec_from_dict
    if not isinstance(items, list) or not items:
        raise ParameterError(f"{path}: requirements.pointing = {items!r}: a list of indices, e.g. "
                             f"[{{index: RPE, axis: pitch, window_s: 1.0, probability: 0.997, confidence: 0.95, "
                             f"max_arcsec: 2.0}}]")
    specs = tuple(spec_from_dict(d, path, f"requirements.pointing[{i}]") for i, d in enumerate(items))
    for i, sp in enumerate(specs):
        if sp.max_arcsec is None:
            raise ParameterError(f"{path}: requirements.pointing[{i}].max_arcsec: required (the bound)")
    return specs


def thresholds(req: dict):
    """The analysis thresholds these requirements are judged with (their settling size)."""
    from ..analysis.run_metrics import Thresholds
    s = req.get("settling")
    pointing = tuple(req.get("pointing", ()))
    if not s:
        return Thresholds(pointing=pointing)
    if "band_deg" in s:
        return Thresholds(band_arcsec=3600.0 * s["band_deg"], pointing=pointing)
    return Thresholds(p2p_deg=s["peak_to_peak_deg"], pointing=pointing)


def settling_name(s: dict) -> str:
    """The requirement's name, which says which settling it is."""
    if "band_deg" in s:
        return f"settling of {s['axis']} into +/-{s['band_deg']:g} deg about zero"
    return f"settling of {s['axis']} to {s['peak_to_peak_deg']:g} deg peak to peak"


def _judge(m: dict, name: str, path: str, value, limit, unit: str, ok, detail: str = "", sense: str = "max") -> Verdict:
    """A verdict on one metric; one that is not evaluable fails, with the reason."""
    if value is None:
        why = m.get("not_evaluable", {}).get(path, "the run gives no value")
        return Verdict(name, None, limit, unit, False, f"not evaluable: {why}", sense)
    return Verdict(name, value, limit, unit, bool(ok(value)), detail, sense)


def _worst(m: dict, group: str, key: str):
    """(name, path, value) of the largest ``key`` over ``m[group]``; value None when one of them
    is not evaluable, (None, None, None) when the group is empty."""
    items = list(m[group].items())
    if not items:
        return None, None, None
    for n, d in items:
        if d[key] is None:
            return n, f"{group}.{n}.{key}", None
    n, d = max(items, key=lambda it: it[1][key])
    return n, f"{group}.{n}.{key}", d[key]


def evaluate(req: dict, m: dict, wheel_capacity_nms: float) -> list[Verdict]:
    """Every requirement of ``req`` against the metrics ``m`` of one run; a requirement whose
    metric is not evaluable fails. Always added: "run completed as planned" and "commands
    valid" (no command rejected by the plant)."""
    out: list[Verdict] = []
    for ax, lim in (req.get("max_pointing_error_deg") or {}).items():
        out.append(_judge(m, f"peak pointing error, {ax}", f"axes.{ax}.peak_error_deg",
                          m["axes"][ax]["peak_error_deg"], lim, "deg", lambda v, lim=lim: v <= lim))
    if "settling" in req:
        s = req["settling"]
        kind = next(k for k in SETTLING_KINDS if k in s)
        th = m["thresholds"]
        used = th["band_arcsec"] / 3600.0 if kind == "band_deg" else th["p2p_deg"]
        if abs(used - s[kind]) > 1e-12:
            raise ValueError("the metrics were computed for another settling size (see thresholds())")
        metric = SETTLING_METRIC[kind]
        out.append(_judge(m, settling_name(s), f"axes.{s['axis']}.{metric}", m["axes"][s["axis"]][metric],
                          s["max_s"], "s", lambda v: v <= s["max_s"], "after the disturbance ends"))
    if "min_oscillation_damping" in req:
        o = req["min_oscillation_damping"]
        path = f"axes.{o['axis']}.oscillation"
        osc = m["axes"][o["axis"]]["oscillation"]
        name = f"damping of the {o['axis']} oscillation"
        fit_from = m["thresholds"]["fit_delay_s"]
        if osc is None and path not in m.get("not_evaluable", {}):
            out.append(Verdict(name, None, o["ratio"], "", True, "evaluable, and no oscillation left above "
                               f"{m['thresholds']['min_amplitude_arcsec']:g} arcsec to fit; limit is a minimum",
                               "min"))
        else:
            out.append(_judge(m, name, path, None if osc is None else osc["damping"], o["ratio"], "",
                              lambda v: v >= o["ratio"], "" if osc is None else
                              f"{osc['frequency_hz']:.4f} Hz, fitted from {fit_from:g} s after the disturbance; "
                              f"limit is a minimum", sense="min"))
    if "min_wheel_momentum_margin" in req:
        name, path, peak = _worst(m, "wheels", "peak_momentum_nms")
        margin = None if peak is None else 1.0 - peak / wheel_capacity_nms
        out.append(_judge(m, "wheel momentum margin", path or "wheels", margin, req["min_wheel_momentum_margin"],
                          "", lambda v: v >= req["min_wheel_momentum_margin"],
                          f"{name} wheel peak {peak or 0:.4g} of {wheel_capacity_nms:g} N m s; limit is a minimum",
                          sense="min"))
    for key, kind in (("no_torque_saturation", "torque"), ("no_momentum_saturation", "momentum")):
        if req.get(key):
            gone = [n for n, w in m["wheels"].items() if w["saturation_events"] is None]
            if gone or not m["wheels"]:
                path = f"wheels.{gone[0]}.saturation_events" if gone else "wheels"
                out.append(_judge(m, f"no {kind} saturation", path, None, 0.0, "s", None))
                continue
            ev = [(n, e) for n, w in m["wheels"].items() for e in w["saturation_events"] if e["kind"] == kind]
            total = sum(e["duration_s"] for _, e in ev)
            first = f"first: {ev[0][0]} wheel at {ev[0][1]['start_s']:.2f} s" if ev else ""
            out.append(Verdict(f"no {kind} saturation", total, 0.0, "s", not ev,
                               f"{len(ev)} events{', ' + first if first else ''}"))
    if "max_boom_tip_deflection_m" in req:
        lim = req["max_boom_tip_deflection_m"]
        name, path, v = _worst(m, "booms", "peak_tip_deflection_m")
        if name is None:
            m.setdefault("not_evaluable", {})["booms"] = "the run has no boom state (a rigid plant)"
        out.append(_judge(m, "peak boom tip deflection", path or "booms", v, lim, "m", lambda x: x <= lim))
    rt = req.get("realtime")
    if rt and m.get("realtime"):
        lat = m["realtime"]["command_latency_s"]
        if "max_command_latency_s" in rt:
            out.append(_judge(m, "command latency, p99", "realtime.command_latency_s",
                              None if lat is None else lat["p99"], rt["max_command_latency_s"], "s",
                              lambda v: v <= rt["max_command_latency_s"]))
        if "max_missed_steps" in rt:
            v = m["realtime"]["missing_commands"]
            out.append(Verdict("missed steps", v, rt["max_missed_steps"], "", v <= rt["max_missed_steps"]))
    for sp in req.get("pointing", ()):
        if sp.interpretation != "temporal":
            continue            # over a campaign's cases: `marsis campaign report` judges it
        from ..analysis.pointing_run import lookup
        key, ix = lookup(m.get("pointing", {}).get("indices", {}), sp)
        if ix is None:
            raise ValueError("the metrics were computed without this pointing index (see thresholds())")
        path = f"pointing.indices.{key}.level_arcsec"
        if ix["level_arcsec"] is None:
            m.setdefault("not_evaluable", {})[path] = ix["detail"]
        out.append(_judge(m, sp.name(), path, ix["level_arcsec"], sp.max_arcsec, "arcsec",
                          lambda v, lim=sp.max_arcsec: v <= lim,
                          f"{ix['independent_samples']:g} independent of {ix['samples']} samples"))
    out.extend(fdir_verdicts(req.get("fdir") or {}, m))
    if "safe_mode" in req:
        lim, md = req["safe_mode"]["max_acquisition_s"], m.get("modes") or {}
        name = f"Sun acquired in safe mode within {lim:g} s"
        if md.get("safe_entered_s") is None:
            m.setdefault("not_evaluable", {})["modes.acquisition_s"] = "the run never entered safe mode"
            out.append(_judge(m, name, "modes.acquisition_s", None, lim, "s", None))
        elif md.get("acquisition_s") is None:
            out.append(Verdict(name, math.inf, lim, "s", False, f"safe mode from {md['safe_entered_s']:g} s, "
                               f"the Sun never acquired"))
        else:
            out.append(Verdict(name, md["acquisition_s"], lim, "s", md["acquisition_s"] <= lim,
                               f"safe mode from {md['safe_entered_s']:g} s"))
    out.append(completed_verdict(m))
    bad = [e for e in m.get("events", []) if e["code"] == "invalid_command"]
    out.append(Verdict("commands valid (none rejected by the plant)", len(bad), 0, "", not bad,
                       bad[0]["text"][:120] if bad else ""))
    return out


def completed_verdict(m: dict) -> Verdict:
    """The run went as planned to its end (its record in the bag says so)."""
    run = m.get("run") or {}
    end = run.get("end", "unknown")
    planned = run.get("planned_duration_s")
    detail = f"{m['duration_s']:g} of {planned:g} s" if planned is not None else "no planned duration recorded"
    whole = planned is not None and m["duration_s"] >= planned - 1e-9
    if end != "completed":
        detail = f"{end.replace('_', ' ')}: {run.get('end_detail') or 'no reason recorded'}; {detail}"
    elif not whole:
        detail = f"the bag holds {detail}"
    return Verdict("run completed as planned", m["duration_s"], planned if planned is not None else float("nan"),
                   "s", end == "completed" and whole, detail)


def fdir_verdicts(r: dict, m: dict) -> list[Verdict]:
    """``requirements.fdir`` on the run's ``fdir`` metrics (from its events)."""
    out = []
    f = m.get("fdir") or {}
    if "max_detection_s" in r:
        lim, fail = r["max_detection_s"], f.get("failure")
        name = f"wheel failure isolated within {lim:g} s"
        if fail is None:
            m.setdefault("not_evaluable", {})["fdir.detection_s"] = "the run has no wheel failure to detect"
            out.append(_judge(m, name, "fdir.detection_s", None, lim, "s", None))
        elif not f["detected"]:
            out.append(Verdict(name, math.inf, lim, "s", False, f"wheel {fail['wheel']} failed ({fail['kind']}) at "
                               f"{fail['t_s']:g} s and was never isolated"))
        else:
            out.append(Verdict(name, f["detection_s"], lim, "s", f["detection_s"] <= lim,
                               f"wheel {fail['wheel']} ({fail['kind']}) from {fail['t_s']:g} s"))
    if r.get("no_false_alarm"):
        bad = [i for i in f.get("isolations", []) if not (f.get("failure") and i["wheel"] == f["failure"]["wheel"]
                                                            and i["step"] >= f["failure"]["step"])]
        out.append(Verdict("no false wheel isolation", f.get("false_alarms", 0), 0, "", not f.get("false_alarms"),
                           f"first: wheel {bad[0]['wheel']} at {bad[0]['t_s']:g} s" if bad else ""))
    return out
