"""The software-in-the-loop harness: a user's controller against the plant, judged from the bag.

:func:`run_sil` takes a scenario (default: the paper's closed loop), puts the user's
controller command in place of the shipped flight software (``adcs``), adds the faults, runs
it with every node as its own process, analyses the recorded bag and checks the
requirements. The bag is kept in every case. Exit codes (``SilResult.code``, and ``marsis
sil``'s): 0 every requirement passed, 1 one failed, 2 bad input (raised as ParameterError
before anything starts), 3 the controller crashed, 4 the controller stopped answering, 5 the
run failed for another reason.
"""
from __future__ import annotations

import re
import shlex
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from ..params import ParameterError, config_dir, deep_update, load_yaml
from .requirements import Verdict, evaluate, load_requirements, thresholds

PASS, FAIL, CRASHED, STOPPED_ANSWERING, RUN_FAILED = 0, 1, 3, 4, 5
DEFAULT_SCENARIO = "paper_closed_loop_flex_2pct.yaml"


@dataclass
class SilResult:
    code: int
    message: str
    bag_dir: Path
    verdicts: list[Verdict] = field(default_factory=list)
    metrics: dict | None = None
    wall_s: float = 0.0

    @property
    def passed(self) -> bool:
        return self.code == PASS

    def failed(self) -> list[Verdict]:
        return [v for v in self.verdicts if not v.passed]

    def table(self) -> str:
        head = {PASS: "PASS: every requirement met", FAIL: f"FAIL: {len(self.failed())} of "
                f"{len(self.verdicts)} requirements not met", CRASHED: "ERROR: the controller crashed",
                STOPPED_ANSWERING: "ERROR: the controller stopped answering",
                RUN_FAILED: "ERROR: the run failed"}.get(self.code, "ERROR: interrupted")
        lines = [f"MARSIS SIL verdict: {head}" + (f" ({self.message})" if self.message else "")]
        lines += [f"  {v.line()}" for v in self.verdicts]
        if self.run_text:
            lines.append(f"  run: {self.run_text}")
        lines.append(f"  bag: {self.bag_dir}")
        return "\n".join(lines)

    @property
    def run_text(self) -> str:
        """How the run ended, from its bag's record."""
        from ..bag.run_record import describe
        try:
            from ..bag.dataset import open_bag
            return describe(open_bag(self.bag_dir).run)
        except Exception:       # no bag at all (stopped before the recorder opened it)
            return ""


def scenario_path(s: str | Path | None) -> Path:
    p = Path(s) if s else config_dir().parent / "scenarios" / DEFAULT_SCENARIO
    shipped = config_dir().parent / "scenarios"
    for name in (str(p), f"{p}.yaml"):                 # a shipped scenario by its file name or its name
        if not p.is_file() and (shipped / name).is_file():
            p = shipped / name
    if not p.is_file():
        raise ParameterError(f"{p}: no such scenario file")
    return p.resolve()


def sil_scenario(scenario: Path, controller, faults: dict | None, out_dir: Path) -> Path:
    """The scenario file of a SIL run: the controller in place of ``adcs``, the faults added."""
    d = load_yaml(scenario, "scenario file")
    if not isinstance(d, dict) or not isinstance(d.get("nodes"), dict):
        raise ParameterError(f"{scenario}: not a scenario (no 'nodes' mapping)")
    d["params_dir"] = str((scenario.parent / d.get("params_dir", "../config")).resolve())
    if controller is not None:
        cmd = shlex.split(controller) if isinstance(controller, str) else [str(c) for c in controller]
        if not cmd:
            raise ParameterError("--controller: an empty command")
        if d.get("sensors") == "flown" and "adcs" in d["nodes"]:
            # the flight software stays as the on-board navigation (its estimate on
            # /marsis/adcs/estimate, no command): the controller may take it or estimate itself
            adcs = d["nodes"]["adcs"]
            adcs["overrides"] = deep_update(dict(adcs.get("overrides") or {}), {"navigation": {"commands": False}})
        else:
            d["nodes"].pop("adcs", None)
        d["nodes"]["controller"] = {"command": cmd}
    elif "adcs" not in d["nodes"] and "controller" not in d["nodes"]:
        raise ParameterError(f"{scenario}: no controller given and the scenario runs none (an open-loop scenario)")
    if faults:
        d["faults"] = deep_update(dict(d.get("faults") or {}), faults)
    out_dir.mkdir(parents=True, exist_ok=True)
    f = out_dir / f"{d.get('name', 'sil')}.sil.yaml"
    f.write_text(yaml.safe_dump(d, sort_keys=False))
    return f


def load_faults(faults) -> dict | None:
    """A faults mapping, or the ``faults:`` of a YAML file (or the whole file)."""
    if faults is None or isinstance(faults, dict):
        return faults
    doc = load_yaml(Path(faults), "fault file")
    if not isinstance(doc, dict):
        raise ParameterError(f"{faults}: a faults file holds a mapping (optionally under 'faults:')")
    return doc.get("faults", doc)


from ..scenario.derived import wheel_capacity_nms  # noqa: E402,F401  (what a scenario's plant gets)


def _controller_node(sc) -> str:
    return "controller" if "controller" in sc.nodes else "adcs"


def classify(res, sc) -> tuple[int, str]:
    """The SIL code of a finished launcher run, and why (128 + signal when interrupted)."""
    if res.code == 0:
        return PASS, ""
    if res.code >= 128:
        return res.code, res.message
    ctrl = _controller_node(sc)
    if re.search(rf"node '{ctrl}' (exited|was killed)", res.message):
        return CRASHED, res.message
    log = (res.bag_dir / "launch" / "plant.log")
    text = log.read_text(errors="replace") if log.is_file() else ""
    m = re.search(r"input timeout after [\d.]+ s: (no message on [^;]*wheel_cmd[^;]*)", text)
    if m:
        return STOPPED_ANSWERING, m.group(1)
    if "rejected input, stopping the run" in text:
        return FAIL, "the plant stopped the run on an invalid command"
    return RUN_FAILED, res.message


def run_sil(controller=None, scenario=None, requirements=None, faults=None, out_dir=None,
            quiet: bool = True, domain_id: int | None = None) -> SilResult:
    """Run a controller command (None: the shipped flight software) against a scenario and
    judge it by ``requirements``; ParameterError for bad input before anything starts."""
    from ..analysis.run_metrics import analyze, series_from_bag
    from ..bag.dataset import open_bag
    from ..bag.reader import BagError
    from ..launch import Scenario, run_scenario
    req = load_requirements(requirements)
    scen = scenario_path(scenario)
    out = Path(out_dir) if out_dir else Path.cwd() / "bags"
    f = sil_scenario(scen, controller, load_faults(faults), out / "sil_scenarios")
    sc = Scenario.load(f, out)
    cap = wheel_capacity_nms(sc)
    res = run_scenario(sc, domain_id, quiet=quiet, show_progress=not quiet)
    code, why = classify(res, sc)
    result = SilResult(code, why, res.bag_dir, wall_s=res.wall_s)
    if code in (PASS, FAIL):
        try:
            result.metrics = analyze(series_from_bag(open_bag(res.bag_dir)), thresholds(req))
        except BagError as exc:
            return SilResult(RUN_FAILED, str(exc), res.bag_dir, wall_s=res.wall_s)
        result.verdicts = evaluate(req, result.metrics, cap)
        if code == PASS and result.failed():
            result.code = FAIL
    return result


def cmd_sil(a) -> int:
    import json
    from ..analysis.analyze_cli import json_safe
    r = run_sil(a.controller, a.scenario, a.requirements, a.faults, a.out, quiet=a.quiet)
    print(r.table())
    if a.json:
        Path(a.json).write_text(json.dumps(json_safe({
            "code": r.code, "message": r.message, "bag": str(r.bag_dir), "run": r.run_text,
            "verdicts": [v.__dict__ for v in r.verdicts],
            "not_evaluable": (r.metrics or {}).get("not_evaluable", {})}), indent=1, default=str))
    return r.code
