"""Campaign benchmarks, side by side in one run:

1. the 1109-case campaign of the paper's closed loop (ros_ws/campaigns/paper_closed_loop.yaml,
   130 s runs) with the default engine (local, one worker per core): wall time (goal 30 s);
2. what each kind of dispersion costs a case (CPU ms, from the rows' own timings): the flight
   software's, sensors' and disturbance's (the plant shared), the vehicle's assembly (bus
   inertia, damping: new matrices, no boom eigen-solution) and the booms' (root springs: a
   boom eigen-solution per case);
3. batches that share the plant: aggregate simulated seconds per wall second (goal 10^4),
   end to end and of the stepping alone;
4. the Dask LocalCluster against the local engine on the paper's 1109 cases, two runs of each interleaved
   (goal: within 10 %);
5. the ROS tier: cases per minute with one and two at once;
6. the flown sensors' campaign (flown_closed_loop): cases per second in process;
7. the worst-case searches of the pitch error and the dipole tip deflection over the paper's
   disturbance limits, with and without zero net momentum, against the linear program's limit.
"""
from __future__ import annotations

import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import yaml

from benchmarks import ROOT

SPEC = ROOT / "ros_ws" / "campaigns" / "paper_closed_loop.yaml"


def run(spec: Path, out: Path, *args: str) -> float:
    t = time.perf_counter()
    r = subprocess.run([sys.executable, "-m", "marsis_sim.cli", "campaign", "run", str(spec), "--out", str(out),
                        "--quiet", *args], capture_output=True, text=True, cwd=ROOT)
    if r.returncode:
        raise SystemExit(f"campaign benchmark failed: {r.stderr[-2000:]}")
    return time.perf_counter() - t


def variant(tmp: Path, name: str, keep: tuple[str, ...] | None = None, drop: tuple[str, ...] = (),
            **campaign) -> Path:
    """The paper spec with only some dispersions (``keep``), or without some (``drop``)."""
    doc = yaml.safe_load(SPEC.read_text())
    doc["campaign"].update(name=name, **campaign)
    doc["campaign"]["scenario"] = str(ROOT / "ros_ws" / "scenarios" / doc["campaign"]["scenario"])
    doc["campaign"]["requirements"] = str(ROOT / "ros_ws" / "requirements" / doc["campaign"]["requirements"])
    d = doc["dispersions"]
    doc["dispersions"] = {k: v for k, v in d.items() if (keep is None or k in keep or k == "run_length")
                          and k not in drop}
    f = tmp / f"{name}.yaml"
    f.write_text(yaml.safe_dump(doc, sort_keys=False))
    return f


PARTS = ("prep_s", "step_s", "analysis_s")


def costs(out: Path) -> dict:
    """Per case the median CPU [ms] of each part, and each part's sum over the cases [s]."""
    from marsis_sim.campaign import load
    df = load(out)
    return {k: 1e3 * float(statistics.median(df[f"time.{k}"])) for k in PARTS} | {
        "sum_s": {k: float(df[f"time.{k}"].sum()) for k in PARTS}, "steps": float(df["m.steps"].median()),
        "cases": len(df), "simulated_s": float(df["m.duration_s"].sum())}


def attribution(n: int = 64) -> dict:
    """Where a case of the paper campaign goes [ms per case]: ``n`` cases prepared and run as
    one batch in this process (as a worker does), the timed parts being the boom
    eigen-solutions (two per case: each case draws its own root springs, so none is shared),
    the exponential integrator's stage matrices, the scenario's check and the oscillation
    fits of the analysis; with the compiled step's cost, what today's numerics cannot go below."""
    import functools
    os.environ.setdefault("MARSIS_CACHE", "memory")
    from marsis_sim.analysis import run_metrics
    from marsis_sim.campaign import inprocess
    from marsis_sim.campaign.case import base_scenario, build
    from marsis_sim.campaign.spec import CampaignSpec
    from marsis_sim.physics.vehicle import dynamics, model
    from marsis_sim.scenario.model import Scenario
    acc: dict = {}

    def timed(owner, name, label, method=False):
        f = getattr(owner, name)
        if method == "class":
            f = f.__func__

        @functools.wraps(f)
        def g(*a, **k):
            t = time.perf_counter()
            try:
                return f(*a, **k)
            finally:
                acc[label] = acc.get(label, 0.0) + time.perf_counter() - t
        setattr(owner, name, classmethod(g) if method == "class" else g)
        return f
    saved = [(model, "solve_boom_modes", timed(model, "solve_boom_modes", "boom eigen-solutions")),
             (run_metrics, "fit_damped_sine", timed(run_metrics, "fit_damped_sine", "oscillation fits")),
             (dynamics.FlexibleSpacecraft, "etd", timed(dynamics.FlexibleSpacecraft, "etd", "stage matrices"))]
    from_dict = timed(Scenario, "from_dict", "scenario check", method="class")
    try:
        spec = CampaignSpec.load(SPEC, None)
        base = base_scenario(spec)
        preps = [inprocess.prepare(spec, build(spec, c, base)) for c in range(n)]
        rows = inprocess.run_batch(spec, preps)
    finally:
        for owner, name, f in saved:
            setattr(owner, name, f)
        Scenario.from_dict = classmethod(from_dict)
    out = {k: 1e3 * v / n for k, v in acc.items()}
    out["preparation"] = 1e3 * statistics.mean(p.prep_s for p in preps)
    out["stepping"] = 1e3 * statistics.mean(r["time.step_s"] for r in rows)
    out["analysis"] = 1e3 * statistics.mean(r["time.analysis_s"] for r in rows)
    return out


def limit(c: dict, cores: int) -> dict:
    """The campaign's floor on this machine: the compiled plant step's cost (a batch of 64
    dispersed vehicles, per case and step) times every case's steps, on all cores; and each
    part's wall share (its CPU over the cores) beside it."""
    from benchmarks.vehicle import plant_step_us
    us = plant_step_us(64, steps=300, shared=False)
    floor = us * 1e-6 * c["steps"] * c["cases"] / cores
    a = attribution()
    fixed = a["boom eigen-solutions"] + a["oscillation fits"] + a["stage matrices"] + 1e3 * us * 1e-6 * c["steps"]
    return {"step_us": us, "limit_s": floor, "parts_wall_s": {k: v / cores for k, v in c["sum_s"].items()},
            "per_case_ms": a, "numerics_floor_s": fixed * 1e-3 * c["cases"] / cores}


def findings(out: Path) -> dict:
    """What the shipped campaign finds (the numbers of `marsis campaign report`): per
    requirement the cases, passes, the pass rate's exact 95 % interval and the reliability
    demonstrated at 95 % confidence, and the worst case's measured value."""
    from marsis_sim.campaign.report import build_report
    rep = build_report(out)
    reqs = []
    for r in rep["requirements"]:
        worst = (rep["worst"].get(r["requirement"]) or [{}])[0]
        reqs.append({"requirement": r["requirement"], "cases": r["cases"], "passed": r["passed"],
                     "ci95": list(r["ci95"]), "demonstrated_95": r["demonstrated"][0.95],
                     "worst_measured": worst.get("measured"), "worst_case": worst.get("case")})
    return {"cases": rep["cases"], "requirements": reqs}


def paper_campaign(tmp: Path, runs: int = 3) -> dict:
    """The shipped 1109-case campaign, run ``runs`` times (this shared machine's speed moves by
    a third between minutes: one run says little): the median wall time and each run's, the
    per-case costs of the median run, what it finds."""
    from benchmarks.runs import reference_s
    before = reference_s()
    walls = [run(SPEC, tmp / f"paper{i}") for i in range(runs)]
    ref = [before, reference_s()]
    mid = sorted(range(runs), key=walls.__getitem__)[runs // 2]
    c = costs(tmp / f"paper{mid}")
    commit = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "HEAD"], capture_output=True, text=True).stdout.strip()
    return {"wall_s": walls[mid], "walls_s": walls, "cases": c["cases"], **c, "reference_s": ref,
            "limit": limit(c, os.cpu_count() or 1), "findings": findings(tmp / f"paper{mid}"), "findings_commit": commit}


def worst_searches(tmp: Path) -> dict:
    """The worst-case searches of the pitch error and the dipole tip over the paper's disturbance
    limits, with and without zero net momentum, each against the linear program's limit."""
    import json
    found = {}
    for metric in ("axes.pitch.peak_error_deg", "booms.dipole_plus_x.peak_tip_deflection_m"):
        for free in (False, True):
            d = tmp / f"worst_{len(found)}"
            t = time.perf_counter()
            r = subprocess.run([sys.executable, "-m", "marsis_sim.cli", "campaign", "worst", "worst_disturbance",
                                "--metric", metric, "--out", str(d), "--maxiter", "15"]
                               + (["--unconstrained"] if free else []), capture_output=True, text=True, cwd=ROOT)
            if r.returncode:
                raise SystemExit(f"worst-case benchmark failed: {r.stderr[-2000:]}")
            w = json.loads((d / "worst.json").read_text())
            lim = w["limit"]
            key = f"{metric}{' (no momentum constraint)' if free else ''}"
            found[key] = {"limit": lim["limit"], "step_s": lim["step_s"], "doublet_fraction": lim["doublet_fraction"],
                          "search_fraction": lim["search_fraction"], "levels_fraction": lim["levels_fraction"],
                          "limit_profile_fraction": lim["limit_profile_fraction"], "cases": w["evaluations"],
                          "wall_s": time.perf_counter() - t}
            print(f"  worst case of {key}: limit {lim['limit']:.5g} (one level per {lim['step_s']:g} s); the "
                  f"doublet {lim['doublet_fraction']:.4f} of it, the search {lim['search_fraction']:.4f}, the "
                  f"12-level program {lim['levels_fraction']:.4f}, the limit's profile on the nonlinear plant "
                  f"{lim['limit_profile_fraction']:.4f} ({w['evaluations']} cases, {time.perf_counter() - t:.0f} s)")
    return found


def main() -> dict:
    cores = os.cpu_count() or 1
    res = {}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        res["paper_1109"] = p = paper_campaign(tmp)
        wall, c = p["wall_s"], p
        lim = c["limit"]
        pw = lim["parts_wall_s"]
        rest = wall - sum(pw.values())
        print(f"  paper closed loop, {c['cases']} cases of 130 s, local engine ({cores} workers): {wall:.1f} s, the "
              f"median of {len(p['walls_s'])} runs ({', '.join(f'{w:.1f}' for w in p['walls_s'])} s) "
              f"(goal 30 s: {'met' if wall <= 30 else 'NOT met'}); per case median prep {c['prep_s']:.0f} ms, "
              f"stepping {c['step_s']:.0f} ms, analysis {c['analysis_s']:.0f} ms; the machine's reference loop "
              f"{c['reference_s'][0]:.3f} s before it, {c['reference_s'][1]:.3f} s after")
        print(f"    the limit: the compiled plant step ({lim['step_us']:.1f} us per case and step, 64 dispersed "
              f"vehicles) x {c['steps']:.0f} steps x {c['cases']} cases / {cores} cores = {lim['limit_s']:.1f} s; "
              f"the wall's parts (CPU / {cores} cores): preparation {pw['prep_s']:.1f} s, stepping {pw['step_s']:.1f} s "
              f"({pw['step_s'] / lim['limit_s']:.1f} x the limit), analysis {pw['analysis_s']:.1f} s, the rest "
              f"(workers' start, storage, idle cores) {rest:.1f} s")
        a = lim["per_case_ms"]
        print(f"    per case (one batch of 64 in process): preparation {a['preparation']:.1f} ms, of it the two boom "
              f"eigen-solutions {a['boom eigen-solutions']:.1f} ms, the stage matrices {a['stage matrices']:.1f} ms, the "
              f"scenario's check {a['scenario check']:.1f} ms; stepping {a['stepping']:.1f} ms; analysis "
              f"{a['analysis']:.1f} ms, of it the oscillation fits {a['oscillation fits']:.1f} ms. Those three and the "
              f"compiled step alone, over the cases and cores: {lim['numerics_floor_s']:.1f} s")
        kinds = {"flight software, sensors, disturbance (plant shared)":
                 ("pitch_kp", "pitch_kd", "roll_gains", "yaw_gains", "attitude_noise", "rate_noise",
                  "pitch_attitude_bias", "pitch_rate_bias", "doublet_start", "doublet_amplitude"),
                 "vehicle assembly (bus inertia, damping)": ("bus_inertia", "structural_damping"),
                 "boom eigen-solution (root springs)": ("dipole_root_springs", "monopole_root_springs")}
        res["kinds"] = {}
        shared = None
        for label, keep in kinds.items():
            f = variant(tmp, f"k{len(res['kinds'])}", keep, cases=256 if shared is None else 128)
            w = run(f, tmp / f.stem)
            c = costs(tmp / f.stem)
            res["kinds"][label] = {"wall_s": w, **c}
            print(f"  dispersions of the {label}: prep {c['prep_s']:.1f} ms, stepping {c['step_s']:.1f} ms, "
                  f"analysis {c['analysis_s']:.1f} ms per case (median)")
            if shared is None:
                shared = (f, w, c)
        f, w, c = shared
        big = variant(tmp, "shared_big", kinds["flight software, sensors, disturbance (plant shared)"], cases=1024,
                      batch_cases=256)
        wb = run(big, tmp / "shared_big")
        cb = costs(tmp / "shared_big")
        step_rate = cb["simulated_s"] / (cb["cases"] * cb["step_s"] / 1e3 / cores)
        e2e = cb["simulated_s"] / wb
        res["shared"] = {"cases": cb["cases"], "wall_s": wb, "end_to_end_x": e2e, "stepping_x": step_rate}
        print(f"  plant shared, {cb['cases']} cases of 130 s in batches of 256: {e2e:,.0f} simulated s per wall s end "
              f"to end; stepping alone {step_rate:,.0f} x real time in aggregate over {cores} workers (goal 10^4: "
              f"{'met' if step_rate >= 1e4 else 'NOT met'})")
        # the flown sensors in process: each case its sensors and its MEKF (Python, case by case)
        flown = ROOT / "ros_ws" / "campaigns" / "flown_closed_loop.yaml"
        wf = run(flown, tmp / "flown")
        cf = costs(tmp / "flown")
        res["flown"] = {"wall_s": wf, "cases_per_s": cf["cases"] / wf, "simulated_x": cf["simulated_s"] / wf, **cf}
        print(f"  flown sensors (flown_closed_loop: {cf['cases']} cases of 100 s, the sensors and the on-board MEKF "
              f"in process): {wf:.1f} s, {cf['cases'] / wf:.1f} cases/s, {cf['simulated_s'] / wf:,.0f} simulated s "
              f"per wall s; per case median prep {cf['prep_s']:.0f} ms, stepping {cf['step_s']:.0f} ms, analysis "
              f"{cf['analysis_s']:.0f} ms")
        # Dask against local in runs side by side (dask, local, local, dask: a change of the
        # machine's load between them hits both alike), each engine's time the sum of its two
        wds, wls = [], []
        for i, name in enumerate(("dask", "local", "local", "dask")):
            w = run(SPEC, tmp / f"paper_{name}_{i}", "--engine", name)
            (wds if name == "dask" else wls).append(w)
        wl, wd = sum(wls) / 2, sum(wds) / 2
        res["engines"] = {"local_s": wl, "dask_s": wd, "ratio": wd / wl, "local_runs_s": wls, "dask_runs_s": wds}
        print(f"  engines, the 1109 cases, interleaved pairs: local {wl:.1f} s, Dask LocalCluster {wd:.1f} s "
              f"({100 * (wd / wl - 1):+.0f} %; goal within 10 %: {'met' if wd <= 1.1 * wl else 'NOT met'}; both "
              f"include starting their workers; runs local {', '.join(f'{x:.1f}' for x in wls)}, dask "
              f"{', '.join(f'{x:.1f}' for x in wds)} s)")
        res["ros"] = {}
        for n in (1, 2):
            f = variant(tmp, f"ros{n}", ("doublet_start", "attitude_noise"), cases=4 * n, tier="ros", keep_bags="none")
            w = run(f, tmp / f.stem, "--workers", str(n))
            res["ros"][n] = 60 * 4 * n / w
            print(f"  ROS tier, {n} at once: {60 * 4 * n / w:.1f} cases of 130 s per minute")
        res["worst"] = worst_searches(tmp)
    return res


if __name__ == "__main__":
    # `python -m benchmarks.campaign --paper`: what the shipped campaign finds, alone, into the last
    # results (benchmarks/results/latest.json: its findings, marked with the commit they ran at;
    # the timings there stay make bench's, measured side by side)
    import json
    from benchmarks import use_installed_packages
    use_installed_packages()
    if not sys.argv[1:]:
        main()
        raise SystemExit(0)
    if sys.argv[1:] == ["--worst"]:             # the searches alone, into the last results
        f = ROOT / "benchmarks" / "results" / "latest.json"
        res = json.loads(f.read_text()) if f.is_file() else {}
        with tempfile.TemporaryDirectory() as tmp:
            res.setdefault("campaigns", {})["worst"] = worst_searches(Path(tmp))
        f.write_text(json.dumps(res, indent=1, default=float))
        raise SystemExit(0)
    if sys.argv[1:] != ["--paper"]:
        raise SystemExit("usage: python -m benchmarks.campaign [--paper | --worst]")
    f = ROOT / "benchmarks" / "results" / "latest.json"
    res = json.loads(f.read_text()) if f.is_file() else {}
    with tempfile.TemporaryDirectory() as tmp:
        wall = run(SPEC, Path(tmp) / "paper")
        fi = findings(Path(tmp) / "paper")
    commit = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "HEAD"], capture_output=True, text=True).stdout.strip()
    res.setdefault("campaigns", {}).setdefault("paper_1109", {}).update(findings=fi, findings_commit=commit)
    f.write_text(json.dumps(res, indent=1, default=float))
    every = fi["requirements"][0]
    print(f"the paper campaign: {fi['cases']} cases in {wall:.1f} s, {every['passed']} meet every requirement; "
          f"wrote its findings into {f}")
