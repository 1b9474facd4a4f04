"""A campaign's pointing performance by the statistical interpretations of ECSS-E-ST-60-10C.

Each case's row holds, per error index (:mod:`..analysis.pointing_run`), its temporal level
at the index's probability and confidence, its largest value over time and its magnitudes'
histogram. Over the cases that ran:

* **temporal**: the worst case's temporal level (every case must meet a temporal requirement);
* **ensemble**: the level that ``probability`` of the cases stay below, at ``confidence``, at
  the worst instant, bounded from above by the same order statistic of each case's maximum
  (:func:`..analysis.pointing_stats.ensemble_of_maxima`);
* **mixed**: the level of all times of all cases together
  (:func:`..analysis.pointing_stats.mixed_from_histograms`, to within a bin of 6 %, never below).

A requirement of the campaign's requirements file with ``interpretation: ensemble`` or
``mixed`` is judged here, once for the campaign (a case cannot be judged on it alone).
"""
from __future__ import annotations

import json

import numpy as np

from ..analysis.pointing_run import PointingSpec, lookup
from ..analysis.pointing_stats import ensemble_of_maxima, mixed_from_histograms


def _cases(df) -> list[dict]:
    out = []
    for s in df["metrics_json"] if "metrics_json" in df.columns else ():
        if isinstance(s, str) and s:
            out.append(json.loads(s))
    return out


def pointing_over_cases(df) -> dict:
    """``{"indices": [...], "requirements": [...]}``: per index the three interpretations'
    levels [arcsec] (None with the reason when not evaluable), per campaign-level requirement
    its verdict."""
    cases = _cases(df)
    if not cases:
        return {"indices": [], "requirements": []}
    keys = list(dict.fromkeys(k for m in cases for k in (m.get("pointing") or {}).get("indices", {})))
    indices = []
    by_key = {}
    for key in keys:
        rows = _rows(cases, key)
        ok = _measured(rows)
        first = rows[0]
        p, c = first["probability"], first["confidence"]
        item = {"key": key, "name": first["name"].split(", ")[0], "axis": first["axis"], "probability": p,
                "confidence": c, "cases": len(rows), "evaluable_cases": len(ok)}
        if not ok:
            why = next((r.get("detail") for r in rows if r.get("detail")), "no case measured it")
            item.update(temporal=None, ensemble=None, mixed=None, detail=why)
        else:
            levels = [r["level_arcsec"] for r in ok]
            n_e = sum(v is None for v in levels)
            item["temporal"] = None if n_e else float(max(levels))
            item["temporal_detail"] = (f"not evaluable in {n_e} of {len(ok)} cases (too few independent samples "
                                       f"in one run)" if n_e else f"the worst of {len(ok)} cases")
            ens, mix = _level(ok, "ensemble", p, c), _level(ok, "mixed", p, c)
            item.update(ensemble=ens.level, ensemble_detail=ens.detail, mixed=mix.level, mixed_detail=mix.detail,
                        mixed_independent=round(mix.independent, 1))
            if len(ok) < len(rows):
                item["detail"] = f"{len(rows) - len(ok)} cases did not measure it"
        indices.append(item)
        by_key[key] = item
    reqs = []
    specs = {json.dumps(sp, sort_keys=True): sp for m in cases
             for sp in (m.get("thresholds") or {}).get("pointing", []) if sp.get("interpretation", "temporal") != "temporal"}
    for d in specs.values():
        sp = PointingSpec(**d)
        key = next((k for k in (lookup(m["pointing"]["indices"], sp)[0] for m in cases if m.get("pointing")) if k),
                   sp.key)
        item = by_key.get(key, {})
        how = sp.interpretation
        st = _level(_measured(_rows(cases, key)), how, sp.probability, sp.confidence)
        level = None if st is None else st.level
        reqs.append({"requirement": sp.name(), "interpretation": how, "measured_arcsec": level,
                     "limit_arcsec": sp.max_arcsec, "passed": level is not None and level <= sp.max_arcsec,
                     "detail": item.get("detail", "no case measured it") if st is None else st.detail})
    return {"indices": indices, "requirements": reqs}


def _rows(cases: list[dict], key: str) -> list[dict]:
    """Index ``key``'s entry in each case's metrics that has it."""
    return [m["pointing"]["indices"][key] for m in cases if key in (m.get("pointing") or {}).get("indices", {})]


def _measured(rows: list[dict]) -> list[dict]:
    """The entries that measured the index (their maximum and histogram are there)."""
    return [r for r in rows if r.get("largest_arcsec") is not None and r.get("histogram") is not None]


def _level(ok: list[dict], how: str, p: float, c: float):
    """The ensemble or mixed :class:`~..analysis.pointing_stats.Statistic` at ``p`` and ``c``
    of the entries ``ok`` (:func:`_measured`; None when there are none)."""
    if not ok:
        return None
    if how == "ensemble":
        return ensemble_of_maxima(np.array([r["largest_arcsec"] for r in ok]), p, c)
    return mixed_from_histograms([r["histogram"] for r in ok], [r["samples"] for r in ok],
                                 [r["independent_samples"] for r in ok], [r["largest_arcsec"] for r in ok], p, c)


def markdown_lines(rep: dict) -> list[str]:
    """The report's section on pointing (empty when the rows hold no index)."""
    pt = rep.get("pointing") or {}
    if not pt.get("indices"):
        return []
    f = lambda v: "n/e" if v is None else f"{v:.4g}"   # noqa: E731
    L = ["", "## Pointing (ECSS-E-ST-60-10C)", "",
         "Each index's level [arcsec] at its probability and confidence, over the cases that ran, in the "
         "standard's three statistical interpretations: temporal (the worst case's level over its own time), "
         "ensemble (the cases at the worst instant, bounded by each case's maximum over time) and mixed (all "
         "times of all cases; to its histogram bin's upper edge, within 6 %). n/e: not evaluable (the samples "
         "cannot support the level at that confidence).", "",
         "| index | probability | confidence | cases | temporal | ensemble | mixed | note |",
         "|---|---|---|---|---|---|---|---|"]
    for i in pt["indices"]:
        note = i.get("detail") or (i.get("temporal_detail") if i.get("temporal") is None else "")
        L.append(f"| {i['key']} | {100 * i['probability']:g} % | {100 * i['confidence']:g} % | "
                 f"{i['evaluable_cases']}/{i['cases']} | {f(i.get('temporal'))} | {f(i.get('ensemble'))} | "
                 f"{f(i.get('mixed'))} | {note} |")
    if pt.get("requirements"):
        L += ["", "Requirements judged over the campaign:", "", "| requirement | measured [arcsec] | limit | passed |",
              "|---|---|---|---|"]
        for r in pt["requirements"]:
            L.append(f"| {r['requirement']} | {f(r['measured_arcsec'])} | {r['limit_arcsec']:g} | "
                     f"{'yes' if r['passed'] else 'NO'} |")
    return L
