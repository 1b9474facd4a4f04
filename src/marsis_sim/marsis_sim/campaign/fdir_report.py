"""The wheels' FDIR and safe mode over a campaign's cases (no ROS imports): the detection
probability of each failure kind and its detection times, the false-alarm rate, and safe mode's
Sun acquisition, each with its confidence bound, from each case's ``fdir`` and ``modes``
metrics (:func:`..analysis.run_metrics.fdir_metrics`, :func:`~..analysis.run_metrics.modes_metrics`).

- Detection: of the cases with a wheel failure, those whose failed wheel was isolated; the
  probability with its exact (Clopper-Pearson) 95 % interval, per kind.
- False alarms: isolations of a wheel that had not failed (or before it did). Per run: the
  cases with one, with their Clopper-Pearson interval; per hour of flight: the count over the
  campaign's simulated time, with the exact Poisson upper bound at 95 % (chi-square with
  2 (k + 1) degrees of freedom over twice the time; 3.0 / T hours with none).
"""
from __future__ import annotations

import json
import math

import numpy as np

from .stats import clopper_pearson


def poisson_upper(k: int, exposure: float, level: float = 0.95) -> float:
    """The one-sided upper bound on a rate from ``k`` events in ``exposure`` (exact)."""
    from scipy.stats import chi2
    return float(chi2.ppf(level, 2 * (k + 1)) / 2.0 / exposure) if exposure > 0 else math.inf


def fdir_over_cases(df) -> dict | None:
    """The FDIR statistics of a campaign's rows (None when no case has an FDIR event or failure)."""
    rows = []
    for s, mj in zip(df["status"], df["metrics_json"]):
        if s != "ok" or not isinstance(mj, str):
            continue
        m = json.loads(mj)
        f = m.get("fdir")
        if f is None:
            continue
        rows.append((f, float(m.get("duration_s") or 0.0)))
    judged = any(c.startswith(("req.no false wheel isolation", "req.wheel failure isolated")) for c in df.columns)
    if not rows or not (judged or any(f["failure"] or f["isolations"] for f, _ in rows)):
        return None
    kinds: dict = {}
    for f, _ in rows:
        if f["failure"]:
            kinds.setdefault(f["failure"]["kind"] or "?", []).append(f)
    detection = {}
    for kind, fs in sorted(kinds.items()):
        n, k = len(fs), sum(bool(f["detected"]) for f in fs)
        t = np.array([f["detection_s"] for f in fs if f["detection_s"] is not None], dtype=float)
        detection[kind] = {"cases": n, "detected": k, "probability": k / n, "ci95": clopper_pearson(k, n),
                           "detection_s": {"p50": float(np.median(t)), "p95": float(np.percentile(t, 95)),
                                           "max": float(t.max())} if t.size else None}
    n = len(rows)
    with_fa = sum(f["false_alarms"] > 0 for f, _ in rows)
    events = sum(int(f["false_alarms"]) for f, _ in rows)
    hours = sum(d for _, d in rows) / 3600.0
    return {"detection": detection,
            "false_alarms": {"cases": n, "cases_with_one": with_fa, "per_run": with_fa / n,
                             "per_run_ci95": clopper_pearson(with_fa, n), "events": events, "hours": hours,
                             "per_hour": events / hours if hours else math.nan,
                             "per_hour_upper95": poisson_upper(events, hours)}}


def safe_over_cases(df) -> dict | None:
    """Safe mode's Sun acquisition over the cases that entered it: how many acquired the Sun,
    the probability with its Clopper-Pearson interval, and the times from safe mode's start."""
    t, n = [], 0
    for s, mj in zip(df["status"], df["metrics_json"]):
        if s != "ok" or not isinstance(mj, str):
            continue
        md = json.loads(mj).get("modes") or {}
        if md.get("safe_entered_s") is None:
            continue
        n += 1
        if md.get("acquisition_s") is not None:
            t.append(md["acquisition_s"])
    if not n:
        return None
    a = np.array(t, dtype=float)
    return {"cases": n, "acquired": len(t), "probability": len(t) / n, "ci95": clopper_pearson(len(t), n),
            "acquisition_s": {"p50": float(np.median(a)), "p95": float(np.percentile(a, 95)),
                              "max": float(a.max())} if a.size else None}


def markdown_lines(rep: dict) -> list[str]:
    L = []
    sm = rep.get("safe_mode")
    if sm:
        lo, hi = sm["ci95"]
        t = sm["acquisition_s"]
        L += ["", "## Safe mode", "",
              f"The Sun acquired in {sm['acquired']} of {sm['cases']} cases that entered safe mode: probability "
              f"{sm['probability']:.4f} [{lo:.4f}, {hi:.4f}] (Clopper-Pearson 95 %)"
              + (f"; the time from safe mode's start p50 {t['p50']:.0f} s, p95 {t['p95']:.0f} s, max {t['max']:.0f} s."
                 if t else ".")]
    fd = rep.get("fdir")
    if not fd:
        return L
    L += ["", "## Wheel FDIR", "",
         "Detection: the cases whose failed wheel was isolated, with the Clopper-Pearson 95 % interval; "
         "false alarms: isolations of a wheel that had not failed, per run (Clopper-Pearson) and per hour of "
         "simulated flight (the exact Poisson 95 % upper bound).", ""]
    if fd["detection"]:
        L += ["| failure | cases | detected | probability [95 % CI] | detection time p50 / p95 / max (s) |",
              "|---|---|---|---|---|"]
        for kind, d in fd["detection"].items():
            lo, hi = d["ci95"]
            t = d["detection_s"]
            L.append(f"| {kind} | {d['cases']} | {d['detected']} | {d['probability']:.4f} [{lo:.4f}, {hi:.4f}] | "
                     + (f"{t['p50']:.2f} / {t['p95']:.2f} / {t['max']:.2f}" if t else "-") + " |")
        L.append("")
    fa = fd["false_alarms"]
    lo, hi = fa["per_run_ci95"]
    L.append(f"False alarms: {fa['events']} in {fa['cases']} runs ({fa['hours']:.2f} h of flight): per run "
             f"{fa['per_run']:.4f} [{lo:.4f}, {hi:.4f}]; per hour {fa['per_hour']:.4g}, at most "
             f"{fa['per_hour_upper95']:.4g} at 95 % confidence.")
    return L


def summary_lines(rep: dict) -> list[str]:
    out = []
    sm = rep.get("safe_mode")
    if sm:
        lo, hi = sm["ci95"]
        out.append(f"  safe mode: the Sun acquired in {sm['acquired']}/{sm['cases']}, probability {sm['probability']:.4f} "
                   f"[{lo:.4f}, {hi:.4f}]" + (f", time max {sm['acquisition_s']['max']:.0f} s" if sm["acquisition_s"] else ""))
    fd = rep.get("fdir")
    if not fd:
        return out
    for kind, d in fd["detection"].items():
        lo, hi = d["ci95"]
        out.append(f"  wheel FDIR, {kind}: detected {d['detected']}/{d['cases']}, probability {d['probability']:.4f} "
                   f"[{lo:.4f}, {hi:.4f}]" + (f", time p95 {d['detection_s']['p95']:.2f} s" if d["detection_s"] else ""))
    fa = fd["false_alarms"]
    out.append(f"  wheel FDIR false alarms: {fa['events']} in {fa['cases']} runs ({fa['hours']:.2f} h): per run at "
               f"most {fa['per_run_ci95'][1]:.4f}, per hour at most {fa['per_hour_upper95']:.4g} (95 %)")
    return out
