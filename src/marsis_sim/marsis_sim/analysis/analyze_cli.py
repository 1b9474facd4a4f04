"""``marsis analyze BAG [BAG ...] [--json FILE]``: the metrics of each run, as text and JSON."""
from __future__ import annotations

import json
import math
from pathlib import Path

from ..bag.dataset import open_bag
from .run_metrics import AXES, Thresholds, analyze, series_from_bag


def _f(x, fmt="{:.4g}") -> str:
    return "-" if x is None or (isinstance(x, float) and math.isnan(x)) else fmt.format(x)


def metrics_text(bag: str, m: dict) -> str:
    d = m["disturbance"]
    th = m["thresholds"]
    lines = [f"{bag}: {m['duration_s']:.3f} s, {m['steps']} steps of {m['dt_s']:.4g} s; disturbance "
             f"{d['start_s']:.3f}-{d['end_s']:.3f} s, peak {d['peak_nm']:.4g} N m",
             f"  axis   peak error (deg / arcsec)   settle {th['band_arcsec']:g}\" (s)  settle "
             f"{th['p2p_deg']:g} deg p-p (s)  oscillation (Hz, damping, half-amplitude s)"]
    for ax in AXES:
        a = m["axes"][ax]
        o = a["oscillation"]
        osc = (f"{o['frequency_hz']:.4f} Hz, {o['damping']:.4f}, {o['half_amplitude_s']:.1f} s"
               if o else "-")
        lines.append(f"  {ax:<5}  {a['peak_error_deg']:.6f} / {a['peak_error_arcsec']:10.2f}"
                     f"        {_f(a['settling_band_s'], '{:8.2f}')}              "
                     f"{_f(a['settling_p2p_s'], '{:8.2f}')}       {osc}")
    for name, w in m["wheels"].items():
        ev = w["saturation_events"]
        evs = ", ".join(f"{e['kind']} {e['start_s']:.2f}-{e['end_s']:.2f} s"
                        f"{' (to the end)' if e['ongoing'] else ''}" for e in ev) or "none"
        lines.append(f"  wheel {name:<6} peak {w['peak_speed_rpm']:9.2f} rpm, |h| {w['peak_momentum_nms']:.4f} N m s, "
                     f"change {w['momentum_change_nms']:.4f} N m s; saturation: {evs}")
    for name, b in m["booms"].items():
        lines.append(f"  boom  {name:<15} peak tip deflection {b['peak_tip_deflection_m']:.5f} m")
    rt = m["realtime"]
    if rt:
        lat = rt["command_latency_s"]
        lines.append(f"  real time: command latency median {_f(lat and lat['median'] * 1e3)} ms, "
                     f"p99 {_f(lat and lat['p99'] * 1e3)} ms, max {_f(lat and lat['max'] * 1e3)} ms; "
                     f"missing commands {rt['missing_commands']}, late {_f(rt.get('late_commands'), '{}')}")
    return "\n".join(lines)


def _json_safe(x):
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if isinstance(x, dict):
        return {k: _json_safe(v) for k, v in x.items()}
    if isinstance(x, list):
        return [_json_safe(v) for v in x]
    return x


def analyze_bags(bags, th: Thresholds = Thresholds()) -> list[dict]:
    runs = []
    for b in bags:
        bag = open_bag(b)
        m = analyze(series_from_bag(bag), th)
        runs.append({"bag": str(b), "incomplete": bag.damage, **m})
    return runs


def cmd_analyze(a) -> int:
    th = Thresholds(band_arcsec=a.band_arcsec, p2p_deg=a.p2p_deg, fit_delay_s=a.fit_delay_s)
    runs = analyze_bags(a.bags, th)
    for r in runs:
        print(metrics_text(r["bag"], r))
        if r["incomplete"]:
            print(f"  INCOMPLETE: {r['incomplete']}")
    if a.json:
        Path(a.json).write_text(json.dumps(_json_safe({"runs": runs}), indent=1))
        print(f"wrote {a.json}")
    return 0


def add_parser(sub) -> None:
    p = sub.add_parser("analyze", help="per run: peak errors, settling, oscillation fits, wheels, booms, latency")
    p.add_argument("bags", nargs="+", metavar="BAG")
    p.add_argument("--json", help="also write {'runs': [...]} here (layout in the README)")
    p.add_argument("--band-arcsec", type=float, default=Thresholds.band_arcsec,
                   help="settling band about zero [arcsec] (default 1)")
    p.add_argument("--p2p-deg", type=float, default=Thresholds.p2p_deg,
                   help="settling peak-to-peak over one period [deg] (default 0.002)")
    p.add_argument("--fit-delay-s", type=float, default=Thresholds.fit_delay_s,
                   help="the oscillation fit starts this long after the disturbance ends [s] (default 10)")
    p.set_defaults(fn=cmd_analyze)
