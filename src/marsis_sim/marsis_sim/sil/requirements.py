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
        "no_momentum_saturation", "max_boom_tip_deflection_m", "realtime")
AXES = ("roll", "pitch", "yaw")
DEFAULT = "paper_closed_loop.yaml"


def requirements_dir() -> Path:
    return config_dir().parent / "requirements"


@dataclass
class Verdict:
    requirement: str
    measured: float | None
    limit: float
    unit: str
    passed: bool
    detail: str = ""

    def line(self) -> str:
        m = "-" if self.measured is None or (isinstance(self.measured, float) and math.isnan(self.measured)) \
            else f"{self.measured:.6g}"
        return (f"{'PASS' if self.passed else 'FAIL'}  {self.requirement:<40} measured {m:>12} {self.unit:<6} "
                f"limit {self.limit:g} {self.unit}{'  (' + self.detail + ')' if self.detail else ''}")


def _number(path, d, key, where, lo=0.0, hi=1e9):
    return check_number(d[key], f"{path}: requirements.{where}{key}", lo, hi)


def load_requirements(path: str | Path | None = None) -> dict:
    """The validated requirements of ``path`` (default: the paper's closed loop)."""
    from ..preflight import check_keys as _check_keys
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
        _check_keys(path, s, ("axis", "band_deg", "max_s"), ("requirements", "settling"))
        if s.get("axis") not in AXES:
            raise ParameterError(f"{path}: requirements.settling.axis = {s.get('axis')!r}: allowed {', '.join(AXES)}")
        _number(path, s, "band_deg", "settling.", 0.0, 180.0)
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
    return r


def thresholds(req: dict):
    """The analysis thresholds these requirements are judged with (their settling band)."""
    from ..analysis.run_metrics import Thresholds
    s = req.get("settling")
    return Thresholds(band_arcsec=3600.0 * s["band_deg"]) if s else Thresholds()


def evaluate(req: dict, m: dict, wheel_capacity_nms: float) -> list[Verdict]:
    """Every requirement of ``req`` against the metrics ``m`` of one run."""
    out: list[Verdict] = []
    for ax, lim in (req.get("max_pointing_error_deg") or {}).items():
        v = m["axes"][ax]["peak_error_deg"]
        out.append(Verdict(f"peak pointing error, {ax}", v, lim, "deg", v <= lim))
    if "settling" in req:
        s = req["settling"]
        if abs(m["thresholds"]["band_arcsec"] - 3600.0 * s["band_deg"]) > 1e-9:
            raise ValueError("the metrics were computed for another settling band (see thresholds())")
        v = m["axes"][s["axis"]]["settling_band_s"]
        ok = v is not None and not math.isnan(v)
        out.append(Verdict(f"settling of {s['axis']} to {s['band_deg']:g} deg", v, s["max_s"], "s",
                           ok and v <= s["max_s"], "after the disturbance ends" if ok
                           else "never settled before the end of the run"))
    if "min_oscillation_damping" in req:
        o = req["min_oscillation_damping"]
        osc = m["axes"][o["axis"]]["oscillation"]
        fit_from = m["thresholds"]["fit_delay_s"]
        if osc is None:
            out.append(Verdict(f"damping of the {o['axis']} oscillation", None, o["ratio"], "", True,
                               "no oscillation left to fit; limit is a minimum"))
        else:
            out.append(Verdict(f"damping of the {o['axis']} oscillation", osc["damping"], o["ratio"], "",
                               osc["damping"] >= o["ratio"],
                               f"{osc['frequency_hz']:.4f} Hz, fitted from {fit_from:g} s after the disturbance; "
                               f"limit is a minimum"))
    if "min_wheel_momentum_margin" in req:
        peak = max((w["peak_momentum_nms"] for w in m["wheels"].values()), default=0.0)
        margin = 1.0 - peak / wheel_capacity_nms
        name = max(m["wheels"], key=lambda n: m["wheels"][n]["peak_momentum_nms"]) if m["wheels"] else "-"
        out.append(Verdict("wheel momentum margin", margin, req["min_wheel_momentum_margin"], "",
                           margin >= req["min_wheel_momentum_margin"],
                           f"{name} wheel peak {peak:.4g} of {wheel_capacity_nms:g} N m s; limit is a minimum"))
    for key, kind in (("no_torque_saturation", "torque"), ("no_momentum_saturation", "momentum")):
        if req.get(key):
            ev = [(n, e) for n, w in m["wheels"].items() for e in w["saturation_events"] if e["kind"] == kind]
            total = sum(e["duration_s"] for _, e in ev)
            first = f"first: {ev[0][0]} wheel at {ev[0][1]['start_s']:.2f} s" if ev else ""
            out.append(Verdict(f"no {kind} saturation", total, 0.0, "s", not ev,
                               f"{len(ev)} events{', ' + first if first else ''}"))
    if "max_boom_tip_deflection_m" in req:
        v = max((b["peak_tip_deflection_m"] for b in m["booms"].values()), default=0.0)
        out.append(Verdict("peak boom tip deflection", v, req["max_boom_tip_deflection_m"], "m",
                           v <= req["max_boom_tip_deflection_m"]))
    rt = req.get("realtime")
    if rt and m.get("realtime"):
        lat = (m["realtime"]["command_latency_s"] or {}).get("p99", float("nan"))
        if "max_command_latency_s" in rt:
            out.append(Verdict("command latency, p99", lat, rt["max_command_latency_s"], "s",
                               not math.isnan(lat) and lat <= rt["max_command_latency_s"]))
        if "max_missed_steps" in rt:
            v = m["realtime"]["missing_commands"]
            out.append(Verdict("missed steps", v, rt["max_missed_steps"], "", v <= rt["max_missed_steps"]))
    bad = [e for e in m.get("events", []) if e["code"] == "invalid_command"]
    out.append(Verdict("commands valid (none rejected by the plant)", len(bad), 0, "", not bad,
                       bad[0]["text"][:120] if bad else ""))
    return out
