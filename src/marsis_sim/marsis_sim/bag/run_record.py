"""The run's record in its bag: what was planned, and how the run ended (no ROS imports).

The launcher hands the plan to the recorder, which writes it into the bag at open (MCAP
``Metadata`` record ``marsis_run``, and ``custom_data.marsis_run`` of ``metadata.yaml``) and
again at close with the end: the reason the launcher wrote into ``launch/run_end.json``
before it stopped the nodes, else what the recorder saw itself. Keys:

    scenario, planned_duration_s, step_s, planned_steps, mode, epoch_utc,
    disturbance: {start_s, end_s} | null      (the profile's planned span, simulation time)
    progress_topic                             (one message per step: the plant's attitude)
    vehicle: {set, bus_pitch_inertia_kgm2, budget_pitch_inertia_kgm2, max_realisable_pitch_kgm2,
              realisable} | {set: rigid, pitch_inertia_kgm2} | null   (the parameter set that ran)
    end: completed | interrupted | node_failed | timed_out | disk_full | unknown
    end_detail: one line (which signal, which node, ...)
    recorded_steps                             (steps of the progress topic in the bag)

A bag recorded before this record existed has none: :func:`read` gives ``{}``.
"""
from __future__ import annotations

import json
from pathlib import Path

ENDS = ("completed", "interrupted", "node_failed", "timed_out", "disk_full", "unknown")
END_FILE = "run_end.json"


def plan(scenario: str, duration_s: float, step_s: float, mode: str, epoch_utc: str | None,
         disturbance: tuple[float, float] | None, progress_topic: str, vehicle: dict | None = None) -> dict:
    """The planned run, as the launcher knows it before the first step."""
    return {"scenario": scenario, "planned_duration_s": float(duration_s), "step_s": float(step_s),
            "planned_steps": int(round(duration_s / step_s)), "mode": mode, "epoch_utc": epoch_utc,
            "disturbance": None if disturbance is None else
            {"start_s": float(disturbance[0]), "end_s": float(disturbance[1])},
            "progress_topic": progress_topic, "vehicle": vehicle}


def completed(plan_: dict) -> dict:
    """The record of a run that went to its end (an in-process run's own record)."""
    return {**plan_, "end": "completed", "end_detail": "", "recorded_steps": plan_["planned_steps"]}


def write_end(launch_dir: Path, end: str, detail: str = "") -> None:
    """The launcher's word on how the run ended, for the recorder to put into the bag."""
    if end not in ENDS:
        raise ValueError(f"run end {end!r}: allowed {', '.join(ENDS)}")
    tmp = launch_dir / (END_FILE + ".tmp")
    tmp.write_text(json.dumps({"end": end, "end_detail": detail}))
    tmp.replace(launch_dir / END_FILE)


def read_end(path: Path | None) -> dict | None:
    """``{end, end_detail}`` from the launcher's file, or None (no file, or not readable)."""
    if path is None:
        return None
    try:
        d = json.loads(Path(path).read_text())
    except (OSError, ValueError):
        return None
    return d if isinstance(d, dict) and d.get("end") in ENDS else None


def finish(run: dict, received_steps: int, end_file: Path | None) -> dict:
    """The record at close: the launcher's end if it wrote one, else ``completed`` when every
    planned step was received and ``unknown`` otherwise."""
    out = dict(run)
    out["recorded_steps"] = max(received_steps - 1, 0)
    told = read_end(end_file)
    if told:
        out.update(told)
    elif "planned_steps" in run and received_steps >= run["planned_steps"] + 1:
        out.update(end="completed", end_detail="")
    elif "end" not in out:
        out.update(end="unknown", end_detail="the recorder was stopped and was not told why")
    return out


def read(metadata_records: dict) -> dict:
    """The record of a bag (``Bag.metadata_records``), ``{}`` if it has none."""
    rec = (metadata_records or {}).get("marsis_run") or {}
    try:
        d = json.loads(rec.get("json", "{}"))
    except ValueError:
        return {}
    return d if isinstance(d, dict) else {}


def describe(run: dict) -> str:
    """One line: ``completed: 1000 of 1000 steps (100 s)``, ``interrupted by SIGINT at step
    229 of 6000 (22.9 of 600 s)``; '' without a record."""
    if not run:
        return ""
    end, n, k = run.get("end", "unknown"), run.get("planned_steps"), run.get("recorded_steps")
    dt = run.get("step_s") or 0.0
    if k is None or n is None:
        where = ""
    else:
        where = f"{k} of {n} steps ({_s(k * dt)} of {_s(n * dt)} s)"
    if end == "completed":
        return f"completed: {where}" if where else "completed"
    detail = run.get("end_detail") or end.replace("_", " ")
    return f"{end.replace('_', ' ')}: {detail}" + (f"; {where}" if where else "")


def describe_vehicle(r: dict | None) -> str:
    """One line of the record's ``vehicle`` (``physics.vehicle.bus_sets.realism``): the set that
    ran and its cost in realism; '' without one."""
    if not r:
        return ""
    if r["set"] == "rigid":
        return f"rigid bus of spacecraft.yaml, no booms (pitch inertia {r['pitch_inertia_kgm2']:.1f} kg m^2)"
    J, b, most = r["bus_pitch_inertia_kgm2"], r["budget_pitch_inertia_kgm2"], r["max_realisable_pitch_kgm2"]
    cost = (f"realisable (the mass budget's masses allow up to {most:.1f})" if r["realisable"] else
            f"NOT realisable: {J / most:.2f} times the {most:.1f} the mass budget's masses allow at most")
    return f"`{r['set']}` set: bus pitch inertia {J:.1f} kg m^2 (the mass budget's {b:.1f}), {cost}"


def _s(x: float) -> str:
    return f"{x:.10g}"
