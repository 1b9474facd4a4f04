"""``marsis analyze BAG [BAG ...] [--json FILE]``: the metrics of each run, as text and JSON."""
from __future__ import annotations

import json
import math
from pathlib import Path

from ..bag.dataset import open_bag
from .run_metrics import AXES, Thresholds, analyze, series_from_bag


def _f(x, fmt="{:.4g}") -> str:
    return "n/e" if x is None or (isinstance(x, float) and math.isnan(x)) else fmt.format(x)


def metrics_text(bag: str, m: dict) -> str:
    """The text of ``marsis analyze``: "n/e" marks a metric that is not evaluable, and the
    reasons follow the table."""
    d = m["disturbance"]
    th = m["thresholds"]
    cut = d.get("recorded_end_s") is not None and d["recorded_end_s"] < d["end_s"]
    note = f" (planned; recorded to {d['recorded_end_s']:g} s)" if cut else ""
    dist = (f"disturbance {d['start_s']:g}-{d['end_s']:g} s{note}, peak {d['peak_nm']:.4g} N m"
            if d["peak_nm"] or d.get("planned_end_s") is not None else "no disturbance")
    lines = [f"{bag}: {m['duration_s']:g} s, {m['steps']} steps of {m['dt_s']:g} s; {dist}"]
    from ..bag.run_record import describe
    lines.append(f"  run: {describe(m.get('run_record') or {}) or m['run']['end'] + ' (' + m['run']['end_detail'] + ')'}")
    lines.append(f"  axis   peak error (deg / arcsec)   settle |error|<={th['band_arcsec']:g}\" (s)   settle "
                 f"p-p<={th['p2p_deg']:g} deg (s)   oscillation (Hz, damping, half-amplitude s)")
    for ax in AXES:
        a = m["axes"][ax]
        o = a["oscillation"]
        osc = (f"{o['frequency_hz']:.4f} Hz, {o['damping']:.4f}, {o['half_amplitude_s']:.1f} s" if o else
               "n/e" if f"axes.{ax}.oscillation" in m["not_evaluable"] else "none")
        lines.append(f"  {ax:<5}  {_f(a['peak_error_deg'], '{:.6f}')} / {_f(a['peak_error_arcsec'], '{:10.2f}')}"
                     f"        {_f(a['settling_band_s'], '{:8.2f}')}                 "
                     f"{_f(a['settling_p2p_s'], '{:8.2f}')}          {osc}")
    for name, w in m["wheels"].items():
        ev = w["saturation_events"]
        evs = "n/e" if ev is None else ", ".join(f"{e['kind']} {e['start_s']:.2f}-{e['end_s']:.2f} s"
                                                 f"{' (to the end)' if e['ongoing'] else ''}" for e in ev) or "none"
        lines.append(f"  wheel {name:<6} peak {_f(w['peak_speed_rpm'], '{:9.2f}')} rpm, |h| "
                     f"{_f(w['peak_momentum_nms'], '{:.4f}')} N m s, change {_f(w['momentum_change_nms'], '{:.4f}')} "
                     f"N m s; saturation: {evs}")
    for name, b in m["booms"].items():
        lines.append(f"  boom  {name:<15} peak tip deflection {_f(b['peak_tip_deflection_m'], '{:.5f}')} m")
    rt = m["realtime"]
    if rt:
        lat = rt["command_latency_s"]
        lines.append(f"  real time: command latency median {_f(lat and lat['median'] * 1e3)} ms, "
                     f"p99 {_f(lat and lat['p99'] * 1e3)} ms, max {_f(lat and lat['max'] * 1e3)} ms; "
                     f"missing commands {rt['missing_commands']}, late {_f(rt.get('late_commands'), '{}')}")
    pt = m.get("pointing") or {}
    if pt.get("indices"):
        b = ", ".join(f"{x:g}" for x in pt["boresight_body"])
        lines.append(f"  pointing (ECSS-E-ST-60-10C; line of sight of the boresight [{b}] in body axes):")
        for ix in pt["indices"].values():
            lvl = ix["level_arcsec"]
            own = ix.get("sample_level_arcsec")
            lines.append(f"    {ix['name']:<64} {_f(lvl, '{:10.3f}')} arcsec" + (
                f"  (n/e: {ix['detail']})" if lvl is None and own is None else
                f"  (the run's own level {own:.3f} arcsec, not claimable: {ix['detail']})" if lvl is None
                else f"  ({ix['independent_samples']:g} independent samples)"))
    md = m.get("modes") or {}
    if md.get("transitions"):
        tr = md["transitions"]
        moves = ", ".join(f"{x['from']} -> {x['to']} at {x['t_s']:g} s" for x in tr[:6])
        lines.append(f"  modes: {moves}" + (f" and {len(tr) - 6} more" if len(tr) > 6 else "")
                     + (f"; the Sun acquired {md['acquisition_s']:g} s into safe mode" if md.get("acquisition_s")
                        is not None else ""))
    f = m.get("fdir") or {}
    if f.get("failure") or f.get("isolations"):
        fl = f.get("failure")
        said = (f"wheel {fl['wheel']} failed ({fl['kind']}) at {fl['t_s']:g} s; " if fl else "no wheel failure; ")
        iso = ", ".join(f"{i['wheel']} at {i['t_s']:g} s" for i in f["isolations"]) or "none"
        lines.append(f"  fdir: {said}isolated: {iso}"
                     + (f"; detected after {f['detection_s']:g} s" if f.get("detection_s") is not None else "")
                     + (f"; {f['false_alarms']} false alarm(s)" if f.get("false_alarms") else ""))
    reasons: dict[str, list[str]] = {}
    for path, why in m["not_evaluable"].items():
        reasons.setdefault(why, []).append(path)
    for why, paths in reasons.items():
        shown = ", ".join(paths[:4]) + (f" and {len(paths) - 4} more" if len(paths) > 4 else "")
        lines.append(f"  not evaluable: {shown}: {why}")
    return "\n".join(lines)


def json_safe(x):
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if isinstance(x, dict):
        return {k: json_safe(v) for k, v in x.items()}
    if isinstance(x, list):
        return [json_safe(v) for v in x]
    return x


def analyze_bags(bags, th: Thresholds = Thresholds()) -> list[dict]:
    runs = []
    for b in bags:
        bag = open_bag(b)
        m = analyze(series_from_bag(bag), th)
        runs.append({"bag": str(b), "incomplete": bag.damage, "run_record": bag.run, **m})
    return runs


def _wheel_capacity_nms(bag: str) -> float:
    """The wheels' momentum capacity of a recorded run (its launch/plant.params.yaml), NaN when
    the bag has none."""
    from ..params import ParameterError, load_yaml
    from ..physics.spacecraft import WheelParams
    from ..scenario.derived import PLANT_PARAMS_FILE
    f = Path(bag) / "launch" / PLANT_PARAMS_FILE
    try:
        return WheelParams.from_dict(load_yaml(f, "plant parameters")).max_momentum_nms
    except (ParameterError, OSError):
        return float("nan")


def cmd_analyze(a) -> int:
    from dataclasses import replace
    th = Thresholds(band_arcsec=a.band_arcsec, p2p_deg=a.p2p_deg, fit_delay_s=a.fit_delay_s,
                    settle_hold_s=a.settle_hold_s)
    req = None
    if a.requirements:             # the thresholds `marsis sil` judges these requirements with
        from ..sil.requirements import load_requirements, thresholds
        req = load_requirements(a.requirements)
        r = thresholds(req)
        th = replace(th, band_arcsec=r.band_arcsec, p2p_deg=r.p2p_deg, pointing=r.pointing)
    runs = analyze_bags(a.bags, th)
    for r in runs:
        print(metrics_text(r["bag"], r))
        if r["incomplete"]:
            print(f"  INCOMPLETE: {r['incomplete']}")
        if req is not None:
            from ..sil.requirements import evaluate
            print(f"  requirements {a.requirements}:")
            for v in evaluate(req, r, _wheel_capacity_nms(r["bag"])):
                print(f"    {v.line()}")
            for sp in req.get("pointing", ()):
                if sp.interpretation != "temporal":
                    print(f"    -    {sp.name()}: over a campaign's cases, not one run (marsis campaign report)")
    if a.json:
        Path(a.json).write_text(json.dumps(json_safe({"runs": runs}), indent=1))
        print(f"wrote {a.json}")
    return 0
