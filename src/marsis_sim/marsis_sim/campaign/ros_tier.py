"""A case as a real ROS run: the case's scenario through ``marsis launch`` (every node its own
process, on a ROS domain of its own), its controller the scenario's (or the spec's
``controller_command``, in place of the flight software as ``marsis sil --controller``
puts it), judged from its bag as ``marsis sil`` judges one.

The row has the in-process row's columns: the metrics and verdicts from the bag, the dispersed
values read back from the plant the node builds from the same parameters. ``keep_bags``
decides which bags stay (``all``, the ``failed`` cases', ``none``); ``marsis campaign rerun``
keeps its bag always.
"""
from __future__ import annotations

import json
import shutil
import time
from dataclasses import dataclass
from pathlib import Path

from .case import Case, case_name
from .spec import CampaignSpec


@dataclass
class RosRun:
    row: dict
    bag_dir: Path
    metrics: dict | None
    verdicts: list
    message: str


def case_dir(spec: CampaignSpec, root: Path, case: Case) -> Path:
    return Path(root) / case_name(spec, case.id)


def run_ros(spec: CampaignSpec, case: Case, out_dir: Path, timeout_s: float | None = None,
            quiet: bool = True) -> RosRun:
    """Run ``case`` through ROS into ``out_dir`` (its scenario file and its bag) and judge it."""
    from ..analysis.run_metrics import analyze, series_from_bag
    from ..bag.dataset import open_bag
    from ..launch.run import run_scenario
    from ..scenario.model import Scenario
    from ..scenario.derived import wheel_capacity_nms
    from ..sil.harness import CRASHED, PASS, RUN_FAILED, STOPPED_ANSWERING, classify, sil_scenario
    from ..sil.requirements import evaluate, load_requirements, thresholds
    from .inprocess import applied_values, metric_columns, prepare, verdict_columns, _json_default
    t0 = time.perf_counter()
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    scen = dict(case.scenario)
    # a campaign's cases are judged, not watched: no scene node (one process fewer per case)
    scen["nodes"] = {n: v for n, v in (scen.get("nodes") or {}).items() if n != "scene"}
    if timeout_s is not None:
        scen["wall_timeout_s"] = max(1.0, min(float(timeout_s), 1e6))
    base = out_dir / f"{case.scenario['name']}.case.yaml"
    import yaml
    base.write_text(yaml.safe_dump(scen, sort_keys=False))
    f = sil_scenario(base, controller_command(spec), None, out_dir)
    sc = Scenario.load(f, out_dir)             # the bag: out_dir/<case name>
    req = load_requirements(spec.requirements_path)
    res = run_scenario(sc, quiet=quiet, show_progress=not quiet)
    code, why = classify(res, sc)
    row = {"case": case.id, "status": "ok", "reason": "", "passed": False}
    row.update({f"draw.{k}": v for k, v in case.draws.items()})
    metrics, verdicts = None, []
    if res.code >= 128:
        raise KeyboardInterrupt(why)
    if code in (CRASHED, STOPPED_ANSWERING, RUN_FAILED) and not _stopped_by_plant(res):
        row.update(status="error", reason=f"the ROS run failed: {why}")
    else:
        try:
            metrics = analyze(series_from_bag(open_bag(res.bag_dir)), thresholds(req))
        except Exception as exc:          # no readable bag
            row.update(status="error", reason=f"the bag of the run cannot be analysed: {exc}")
    if metrics is not None:
        verdicts = evaluate(req, metrics, wheel_capacity_nms(sc))
        p = prepare(spec, case)
        ctrl_applied = {}
        if p.node is not None and spec.controller_command is None:
            from .inprocess import batch_controller
            ctrl_applied = batch_controller(spec, [p], {})[1][0]
        row["passed"] = code == PASS and all(v.passed for v in verdicts)
        row.update(applied_values(spec, p.sc, p.model, p.initial, ctrl_applied, p.profile, p.injector, p.sensing))
        row.update(metric_columns(metrics))
        row.update(verdict_columns(verdicts))
        row["metrics_json"] = json.dumps(metrics, default=_json_default)
    row["bag"] = str(res.bag_dir)
    row["wall_s"] = time.perf_counter() - t0
    return RosRun(row, res.bag_dir, metrics, verdicts, why)


def controller_command(spec: CampaignSpec) -> str | None:
    """The spec's ``controller_command``, ``{spec_dir}`` replaced by the spec's directory."""
    c = spec.controller_command
    return None if c is None else c.replace("{spec_dir}", str(spec.path.parent))


def _stopped_by_plant(res) -> bool:
    """The plant stopped the run on an invalid command (``loop.invalid_command: stop``): the
    bag holds the run to that step, and the case is judged from it, as in process."""
    log = Path(res.bag_dir) / "launch" / "plant.log"
    return log.is_file() and "rejected input, stopping the run" in log.read_text(errors="replace")


def run_case(spec: CampaignSpec, case: Case, deadline: float | None, factories: dict | None = None) -> dict:
    """The row of a case of the ``ros`` tier (the campaign's bags under its directory's
    ``bags/``, kept as ``keep_bags`` says)."""
    root = Path(spec.results_dir) if spec.results_dir else Path.cwd() / "campaign_bags"
    d = case_dir(spec, root / "bags", case)
    timeout = None if deadline is None else max(deadline - time.monotonic(), 1.0)
    r = run_ros(spec, case, d, timeout)
    keep = spec.keep_bags == "all" or (spec.keep_bags == "failed" and not r.row["passed"])
    if not keep:
        shutil.rmtree(d, ignore_errors=True)
        r.row["bag"] = ""
    return r.row
