"""``marsis campaign report DIR``: the statistics of a campaign, as a summary on the terminal
and a Markdown report with figures (no ROS imports).

Per requirement: passes of the cases, the pass rate with its Clopper-Pearson interval, the
reliability demonstrated at 90/95/99 % confidence, and the cases needed for a target (with no
failure, and with the failures seen so far). A case that did not run to its end (it raised,
timed out or crashed) counts as not passing: it did not show the requirement met. A
requirement whose metric was not evaluable in a case fails in it (the SIL rule).

Per metric: percentiles, and a histogram with the requirement's limit; the worst cases of
each requirement with their dispersed values; a ranking of the dispersions by the rank
correlation (Spearman) of each with each requirement's margin, and Sobol indices (SALib) when
the campaign ran a Saltelli design.
"""
from __future__ import annotations

import json
import math
import re
from pathlib import Path

import numpy as np

from . import store
from .stats import cases_needed, clopper_pearson, reliability_lower_bound

CONFIDENCES = (0.90, 0.95, 0.99)
PERCENTILES = (1, 5, 50, 95, 99)


def requirement_names(df) -> list[str]:
    return [c[len("req."):-len(".passed")] for c in df.columns if c.startswith("req.") and c.endswith(".passed")]


def dimensions(df) -> list[str]:
    """The dispersions' random numbers that vary in these cases (a fixed one says nothing)."""
    return [c for c in df.columns if c.startswith("draw.") and _numeric(df[c]) and df[c].nunique(dropna=True) > 1]


def _numeric(col) -> bool:
    from pandas.api.types import is_bool_dtype, is_numeric_dtype
    return is_numeric_dtype(col) and not is_bool_dtype(col)


def requirement_stats(df, name: str, target: float, confidence: float) -> dict:
    """The statistics of one requirement (``name``: ``*`` for every requirement at once)."""
    n = len(df)
    ok = (df["status"] == "ok").to_numpy()
    passed = df["passed"].to_numpy(dtype=bool) if name == "*" else df[f"req.{name}.passed"].fillna(False).to_numpy(bool)
    k = int((passed & ok).sum())
    lo, hi = clopper_pearson(k, n)
    f = n - k
    need_f = cases_needed(target, confidence, f)
    return {"requirement": name, "cases": n, "passed": k, "failed": f, "rate": k / n if n else math.nan,
            "ci95": (lo, hi), "demonstrated": {c: reliability_lower_bound(k, n, c) for c in CONFIDENCES},
            "target": target, "confidence": confidence,
            "cases_for_target_no_failure": cases_needed(target, confidence, 0),
            "cases_for_target_with_failures": need_f,
            "further_cases": max(need_f - n, 0),
            "target_reachable": hi >= target}


def spearman(df, dims: list[str], column: str) -> list[tuple[str, float]]:
    """Rank correlation of each dimension with ``column``, strongest first (NaN rows left out)."""
    from scipy.stats import spearmanr
    y = df[column].to_numpy(dtype=float)
    good = np.isfinite(y)
    out = []
    if good.sum() < 3 or np.nanstd(y) == 0:
        return out
    for d in dims:
        x = df[d].to_numpy(dtype=float)
        m = good & np.isfinite(x)
        if m.sum() < 3 or np.std(x[m]) == 0:
            continue
        rho = float(spearmanr(x[m], y[m]).statistic)
        out.append((d[len("draw."):], rho))
    return sorted(out, key=lambda t: -abs(t[1]))


def sobol_indices(df, dims_all: list[str], column: str, n_base: int) -> list[tuple[str, float, float]] | None:
    """First-order and total Sobol indices of ``column`` (SALib, Saltelli design with second
    order) per dimension, largest total first; a case that did not give a number takes the
    worst margin seen (conservative). None when the rows are not a whole design."""
    from SALib.analyze import sobol
    d = len(dims_all)
    if len(df) != n_base * (2 * d + 2):
        return None
    y = df.sort_values("case")[column].to_numpy(dtype=float)
    if not np.isfinite(y).any():
        return None
    y = np.where(np.isfinite(y), y, np.nanmin(y))
    if np.std(y) == 0:
        return None                       # a margin that never changed says nothing of the inputs
    problem = {"num_vars": d, "names": dims_all, "bounds": [[0.0, 1.0]] * d}
    si = sobol.analyze(problem, y, calc_second_order=True, print_to_console=False, seed=0)
    rows = [(n[len("draw."):], float(s1), float(st)) for n, s1, st in zip(dims_all, si["S1"], si["ST"])]
    return sorted(rows, key=lambda t: -t[2])


def _slug(s: str) -> str:
    return re.sub(r"[^a-z0-9]+", "_", s.lower()).strip("_")[:60]


def _histogram(values: np.ndarray, limit: float, sense: str, title: str, unit: str, path: Path) -> None:
    from ..analysis.style import legend_below, pyplot, save
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    v = values[np.isfinite(values)]
    if v.size:
        ax.hist(v, bins=min(60, max(10, int(np.sqrt(v.size)))), color="#4c72b0", alpha=0.85)
    ax.axvline(limit, color="#c44e52", lw=2, label=f"limit ({sense} {limit:g})")
    ax.set_xlabel(f"{title} [{unit}]" if unit else title)
    ax.set_ylabel("cases")
    missing = int((~np.isfinite(values)).sum())
    ax.set_title(f"{title}: {v.size} cases" + (f", {missing} not evaluable" if missing else ""), fontsize=10)
    legend_below(ax)
    save(fig, path)


def _fmt(x, digits: int = 4) -> str:
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "-"
    if isinstance(x, float):
        return f"{x:.{digits}g}"
    return str(x)


def build_report(d: Path, target: float = 0.9973, confidence: float = 0.95, figures: Path | None = None) -> dict:
    """Every number of the report (and the figures into ``figures``, when given)."""
    df = store.load(d)
    head = store.campaign_header(d)
    reqs = requirement_names(df)
    dims = dimensions(df)
    out = {"campaign": head["name"], "planned_cases": head["cases"], "cases": len(df),
           "status": df["status"].value_counts().to_dict() if len(df) else {},
           "sampling": head["sampling"], "seed": head["seed"], "tier": head["tier"], "code": head["code"],
           "requirements": [], "metrics": [], "worst": {}, "sensitivity": {}, "sobol": {}}
    if not len(df):
        return out
    out["requirements"].append(requirement_stats(df, "*", target, confidence))
    from .pointing import pointing_over_cases
    out["pointing"] = pointing_over_cases(df)
    from .fdir_report import fdir_over_cases, safe_over_cases
    out["fdir"] = fdir_over_cases(df)
    out["safe_mode"] = safe_over_cases(df)
    for r in reqs:
        out["requirements"].append(requirement_stats(df, r, target, confidence))
    # the metrics' spread
    for c in [c for c in df.columns if c.startswith("m.") and _numeric(df[c])]:
        v = df[c].to_numpy(dtype=float)
        fin = v[np.isfinite(v)]
        if not fin.size or np.all(fin == fin[0]):
            continue
        out["metrics"].append({"metric": c[2:], "n": int(fin.size), "not_evaluable": int(v.size - fin.size),
                               **{f"p{p}": float(np.percentile(fin, p)) for p in PERCENTILES},
                               "max": float(fin.max())})
    all_dims = [c for c in df.columns if c.startswith("draw.")]
    for r in reqs:
        margin = f"req.{r}.margin"
        m = df[margin].to_numpy(dtype=float)
        order = np.argsort(np.where(np.isfinite(m), m, -np.inf), kind="stable")[:5]
        out["worst"][r] = [{"case": int(df["case"].iloc[i]), "margin": float(m[i]),
                            "measured": float(df[f"req.{r}.measured"].iloc[i]),
                            "draws": {k[len("draw."):]: float(df[k].iloc[i]) for k in dims}} for i in order]
        out["sensitivity"][r] = spearman(df, dims, margin)
        if head["sampling"] == "saltelli":
            n_base = head["cases"] // (2 * len(all_dims) + 2) if all_dims else 0
            out["sobol"][r] = sobol_indices(df, all_dims, margin, n_base)
        if figures is not None:
            limit = float(df[f"req.{r}.limit"].dropna().iloc[0]) if df[f"req.{r}.limit"].notna().any() else math.nan
            if math.isfinite(limit):
                figures.mkdir(parents=True, exist_ok=True)
                f = figures / f"req_{_slug(r)}.png"
                sense = "<=" if _sense(df, r) == "max" else ">="
                _histogram(df[f"req.{r}.measured"].to_numpy(dtype=float), limit, sense, r, _unit(df, r), f)
                out.setdefault("figures", {})[r] = f.name
    return out


def _sense(df, r: str) -> str:
    """``max`` when the measured value must stay at or below the limit, ``min`` above it."""
    col = f"req.{r}.sense"
    return str(df[col].dropna().iloc[0]) if col in df.columns and df[col].notna().any() else "max"


def _unit(df, r: str) -> str:
    col = f"req.{r}.unit"
    return str(df[col].dropna().iloc[0]) if col in df.columns and df[col].notna().any() else ""


def markdown(rep: dict) -> str:
    L = [f"# Campaign {rep['campaign']}", ""]
    st = ", ".join(f"{v} {k}" for k, v in rep["status"].items())
    L += [f"{rep['cases']} of {rep['planned_cases']} planned cases ({st}); sampling {rep['sampling']}, seed "
          f"{rep['seed']}, tier {rep['tier']}; code {rep['code'].get('version', '')} "
          f"(commit {rep['code'].get('commit', '')[:12] or 'unknown'}, source {rep['code'].get('source', '')}).", ""]
    if rep["cases"] < rep["planned_cases"]:
        L += [f"**Incomplete**: {rep['planned_cases'] - rep['cases']} cases have not run "
              f"(`marsis campaign run SPEC --out DIR --resume`).", ""]
    if not rep["requirements"]:
        return "\n".join(L + ["No case has finished."])
    r0 = rep["requirements"][0]
    L += ["## Requirements", "",
          "Passes of the cases that ran (a case that raised, timed out or crashed counts as not passing), the "
          "pass rate with its exact (Clopper-Pearson) 95 % interval, the reliability the cases demonstrate "
          "(one-sided lower bound) at three confidences, and the cases that would demonstrate "
          f"R = {r0['target']:g} at {100 * r0['confidence']:g} % confidence: with no failure (success-run "
          "theorem), and with the failures seen so far allowed.", "",
          "| requirement | passed | rate [95 % CI] | R at 90 % | R at 95 % | R at 99 % | cases for target (0 failures) "
          "| with the failures seen | further cases |", "|---|---|---|---|---|---|---|---|---|"]
    for r in rep["requirements"]:
        lo, hi = r["ci95"]
        name = "every requirement" if r["requirement"] == "*" else r["requirement"]
        further = str(r["further_cases"]) if r["target_reachable"] else \
            f"not reachable (rate at most {hi:.4f} < {r['target']:g})"
        L.append(f"| {name} | {r['passed']}/{r['cases']} | {r['rate']:.4f} [{lo:.4f}, {hi:.4f}] | "
                 + " | ".join(f"{r['demonstrated'][c]:.4f}" for c in CONFIDENCES)
                 + f" | {r['cases_for_target_no_failure']} | {r['cases_for_target_with_failures']} | {further} |")
    L += ["", "## Metrics", "", "| metric | cases | not evaluable | " + " | ".join(f"p{p}" for p in PERCENTILES)
          + " | max |", "|---|---|---|" + "---|" * (len(PERCENTILES) + 1)]
    for m in rep["metrics"]:
        L.append(f"| {m['metric']} | {m['n']} | {m['not_evaluable']} | "
                 + " | ".join(_fmt(m[f'p{p}']) for p in PERCENTILES) + f" | {_fmt(m['max'])} |")
    from .pointing import markdown_lines
    L += markdown_lines(rep)
    from .fdir_report import markdown_lines as fdir_lines
    L += fdir_lines(rep)
    for r, rows in rep["worst"].items():
        L += ["", f"## {r}", ""]
        if rep.get("figures", {}).get(r):
            L += [f"![{r}](figures/{rep['figures'][r]})", ""]
        sens = rep["sensitivity"].get(r) or []
        if sens:
            L += ["Sensitivity (Spearman rank correlation with the margin; positive: a larger value gives more "
                  "margin): " + ", ".join(f"{n} {rho:+.2f}" for n, rho in sens[:6]) + ".", ""]
        sob = rep["sobol"].get(r)
        if sob:
            L += ["Sobol indices (SALib; first order, total): " + ", ".join(f"{n} {s1:.2f}/{stt:.2f}"
                                                                          for n, s1, stt in sob[:6]) + ".", ""]
        L += ["Worst cases (`marsis campaign rerun DIR CASE` replays one through ROS):", "",
              "| case | margin | measured | dispersed values |", "|---|---|---|---|"]
        for w in rows:
            vals = ", ".join(f"{k} {v:.4g}" for k, v in w["draws"].items())
            L.append(f"| {w['case']} | {_fmt(w['margin'])} | {_fmt(w['measured'])} | {vals} |")
    return "\n".join(L) + "\n"


def summary_lines(rep: dict) -> list[str]:
    lines = [f"campaign {rep['campaign']}: {rep['cases']} of {rep['planned_cases']} cases"]
    for r in rep["requirements"]:
        lo, hi = r["ci95"]
        name = "every requirement" if r["requirement"] == "*" else r["requirement"]
        lines.append(f"  {name}: {r['passed']}/{r['cases']} passed, rate {r['rate']:.4f} [{lo:.4f}, {hi:.4f}], "
                     f"R >= {r['demonstrated'][0.95]:.4f} at 95 %"
                     + (f"; {r['further_cases']} more cases for R = {r['target']:g}" if r["target_reachable"]
                        else f"; R = {r['target']:g} not reachable"))
    for r in (rep.get("pointing") or {}).get("requirements", []):
        m = "not evaluable" if r["measured_arcsec"] is None else f"{r['measured_arcsec']:.4g} arcsec"
        lines.append(f"  {r['requirement']} (over the campaign): {'PASS' if r['passed'] else 'FAIL'}, {m}, "
                     f"limit {r['limit_arcsec']:g} arcsec")
    from .fdir_report import summary_lines as fdir_summary
    return lines + fdir_summary(rep)


def write_report(d: Path, out: Path | None = None, target: float = 0.9973, confidence: float = 0.95) -> Path:
    """Write ``report.md`` (and ``report.json``, ``figures/``) into ``out`` (default
    ``DIR/report``), print the summary; returns the Markdown file."""
    from ..params import ParameterError
    for name, v in (("--target", target), ("--confidence", confidence)):
        if not 0 < v < 1:
            raise ParameterError(f"{name} = {v}: allowed a number in (0, 1)")
    d = Path(d)
    out = Path(out) if out else d / "report"
    out.mkdir(parents=True, exist_ok=True)
    rep = build_report(d, target, confidence, out / "figures")
    (out / "report.md").write_text(markdown(rep))
    (out / "report.json").write_text(json.dumps(rep, indent=1, default=str))
    for line in summary_lines(rep):
        print(line)
    return out / "report.md"
