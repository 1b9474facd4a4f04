"""The booms' share of the pointing error: a campaign's scenario run twice in process, as it is
and with the booms held rigid, by the ECSS-E-ST-60-10C indices of ``pointing.yaml``.

The rigid twin is the same vehicle with no flexible mode (``vehicle.modes_per_boom: 0``: the
booms' mass and inertia kept, rigidly attached), the same controller, disturbance, sensors and
seeds, so that the difference of the two attitudes is what the booms' flexibility adds. Per
index: the level of each run and the level of that difference (the booms' own contribution,
measured as an index of its own: by the triangle inequality the flexible run's error is at
most the rigid run's plus it). A 100 s doublet is worth too few independent samples for a
99.7 % level at 95 % confidence, so the levels compared are the runs' own sample levels (the
plain quantile of their samples: what these runs did, claimed at no confidence). This makes
the paper's closing claim, that the booms add "negligible error to the mission science
pointing accuracy and jitter", a number.
"""
from __future__ import annotations

import copy

import numpy as np

from .case import Case, _absolute, base_scenario, build
from .spec import CampaignSpec


#: below this level [arcsec] an index measures rounding, not motion: no share is stated
FLOOR_ARCSEC = 1e-6


def rigid_twin(scenario: dict) -> dict:
    """The scenario with its booms held rigid (the plant's overrides, the rest unchanged)."""
    d = copy.deepcopy(scenario)
    plant = d["nodes"]["plant"]
    ov = plant.setdefault("overrides", {}) or {}
    ov.setdefault("vehicle", {})["modes_per_boom"] = 0
    plant["overrides"] = ov
    d["name"] = f"{d.get('name', 'scenario')}_rigid_booms"
    return d


def _series(spec: CampaignSpec, case: Case, factories: dict):
    from .inprocess import case_series, prepare, step_batch
    p = prepare(spec, case)
    trs, _, _ = step_batch(spec, [p], None, factories)
    return case_series(p, trs[0])


def _series_of(job) -> object:
    spec, case = job
    return _series(spec, case, {})


def _all_series(spec: CampaignSpec, cases: list) -> list:
    """The series of ``cases`` (each run alone), on the machine's cores when there are several
    (forked workers: each case is independent; the results are the sequential ones)."""
    import os
    n = min(len(cases), os.cpu_count() or 1)
    if n < 2:
        factories: dict = {}
        return [_series(spec, c, factories) for c in cases]
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor
    with ProcessPoolExecutor(max_workers=n, mp_context=multiprocessing.get_context("fork")) as pool:
        return list(pool.map(_series_of, [(spec, c) for c in cases]))


def boom_share(spec: CampaignSpec, cases: int = 0) -> dict:
    """The nominal case (the base scenario, no dispersion) and the first ``cases`` dispersed
    cases of ``spec``, each beside its rigid twin: ``{"scenario", "cases": [{"case", "indices":
    {key: {"name", "flexible_arcsec", "rigid_arcsec", "booms_arcsec", "share", "requirement_arcsec",
    "of_requirement"}}}]}`` (levels the sample levels; ``share``: the booms' contribution over
    the flexible run's level; ``of_requirement``: over the bound of the spec's requirement on
    that index, where it has one)."""
    from ..analysis.pointing_run import PointingSpec, default_pointing, evaluate_indices, relative_error_rad
    base = base_scenario(spec)
    if base.merged.get("plant", {}).get("plant", {}).get("model", "flexible") == "rigid":
        from ..params import ParameterError
        raise ParameterError(f"{spec.scenario_path}: the plant is rigid (plant.model: rigid): it has no booms to hold")
    boresight, specs = default_pointing()
    from ..sil.requirements import load_requirements
    bounds = {sp.key: sp.max_arcsec for sp in load_requirements(spec.requirements_path).get("pointing", ())}
    todo = [("nominal", Case(-1, {}, _absolute(spec, spec.scenario)))]
    todo += [(i, build(spec, i, base)) for i in range(cases)]
    runs = _all_series(spec, [x for _, c in todo for x in (c, Case(c.id, c.draws, rigid_twin(c.scenario)))])
    out = []
    for j, (label, c) in enumerate(todo):
        flex, rig = runs[2 * j], runs[2 * j + 1]
        t = flex.t_s
        fi = evaluate_indices(t, flex.euler_rad, specs, boresight, flex.euler_est_rad)
        ri = evaluate_indices(t, rig.euler_rad, specs, boresight, rig.euler_est_rad)
        bi = evaluate_indices(t, flex.euler_rad, specs, boresight,
                              error_rad=relative_error_rad(flex.euler_rad, rig.euler_rad))
        rows = {}
        for key, f in fi.items():
            if f["sample_level_arcsec"] is None or key.startswith("AKE"):
                continue                  # (the knowledge error is the estimator's, not the pointing's)
            fl, rl, bl = f["sample_level_arcsec"], ri[key]["sample_level_arcsec"], bi[key]["sample_level_arcsec"]
            index = PointingSpec(f["index"], f["axis"], window_s=f["window_s"], separation_s=f["separation_s"])
            rows[key] = {"name": f"{index.label()}, {100 * f['probability']:g} % of the run's samples",
                         "flexible_arcsec": fl, "rigid_arcsec": rl, "booms_arcsec": bl,
                         "requirement_arcsec": bounds.get(key),
                         "of_requirement": bl / bounds[key] if bounds.get(key) else None,
                         # an axis the run does not move (the paper's doublet is about pitch alone) has no share
                         "share": bl / fl if fl > FLOOR_ARCSEC else None}
        out.append({"case": label, "draws": dict(c.draws), "indices": rows,
                    "peak_tip_deflection_m": float(np.linalg.norm(flex.tip_deflection_body_m, axis=2).max())
                    if flex.tip_deflection_body_m.size else 0.0})
    return {"scenario": str(spec.scenario_path.name), "sensors": base.sensors, "cases": out}


def markdown_lines(res: dict) -> list[str]:
    """A table per case: each index's level flexible, rigid and of the booms' contribution."""
    L = [f"The booms' share of the pointing error of {res['scenario']} (sensors {res['sensors']}): each index's "
         f"level in the run as it is, in its twin with the booms held rigid, and of the difference of the two "
         f"attitudes (what the booms' flexibility adds) [arcsec].", ""]
    for c in res["cases"]:
        L += [f"Case {c['case']} (peak boom tip deflection {c['peak_tip_deflection_m']:.3g} m):", "",
              "| index | flexible | booms rigid | the booms' contribution | share | of the requirement's bound |",
              "|---|---|---|---|---|---|"]
        for key, r in c["indices"].items():
            share = "-" if r["share"] is None else f"{100 * r['share']:.2g} %"
            req = "-" if r["of_requirement"] is None else f"{100 * r['of_requirement']:.2g} % of {r['requirement_arcsec']:g}"
            L.append(f"| {r['name']} | {r['flexible_arcsec']:.4g} | {r['rigid_arcsec']:.4g} | "
                     f"{r['booms_arcsec']:.3g} | {share} | {req} |")
        L.append("")
    return L
