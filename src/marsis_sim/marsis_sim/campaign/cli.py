"""``marsis campaign run | report | rerun | worst``."""
from __future__ import annotations

from pathlib import Path

from ..errors import ParameterError


def default_out(spec) -> Path:
    from ..workspace import root
    return root() / "campaigns" / spec.name


def spec_file(s: str) -> Path:
    """A spec path, or the name of one in ros_ws/campaigns."""
    from ..workspace import root
    p = Path(s)
    if p.is_file():
        return p
    shipped = root() / "ros_ws" / "campaigns"
    for cand in (shipped / s, shipped / f"{s}.yaml"):
        if "/" not in s and cand.is_file():
            return cand
    if "/" not in s and not s.endswith((".yaml", ".yml")):
        from ..keycheck import closest
        names = sorted(f.stem for f in shipped.glob("*.yaml"))
        raise ParameterError(f"campaign spec {s!r}: no such file, and no shipped spec of that name: "
                             f"{closest(s, names)}shipped: {', '.join(names)}")
    return p


def check_engine_options(a) -> None:
    """--scheduler and --connect-timeout go with --engine dask; --workers is 1 or more."""
    if a.workers is not None and a.workers < 1:
        raise ParameterError(f"--workers = {a.workers}: allowed 1 or more")
    if a.scheduler and a.engine != "dask":
        raise ParameterError(f"--scheduler {a.scheduler}: a scheduler is Dask's; add --engine dask (the engine is "
                             f"{a.engine!r})")
    if not 0 < a.connect_timeout <= 3600:
        raise ParameterError(f"--connect-timeout = {a.connect_timeout:g}: allowed above 0 and up to 3600 s")


def resume_command(a, out: Path) -> str:
    """The command that resumes this run: its spec, cases, output and engine as given."""
    import shlex
    words = ["marsis", "campaign", "run", a.spec, "--out", str(out)]
    if a.cases is not None:
        words += ["--cases", str(a.cases)]
    if a.engine != "local":
        words += ["--engine", a.engine]
    if a.scheduler:
        words += ["--scheduler", a.scheduler]
    return " ".join(shlex.quote(w) for w in words + ["--resume"])


def results_dir(s: str) -> Path:
    """A campaign's results directory: as given, else (a relative path that is not there) the
    same path in the workspace, where ``campaign run`` puts them by default."""
    from ..workspace import root
    p = Path(s)
    if p.exists() or p.is_absolute():
        return p
    cand = root() / p
    return cand if cand.exists() else p


def cmd_run(a) -> int:
    import sys
    from .run import run_campaign
    from .spec import CampaignSpec
    check_engine_options(a)
    # the pre-flight checks run in run_campaign, beside the start of the case processes
    spec = CampaignSpec.load(spec_file(a.spec), a.cases, preflight=a.dry_run)
    out = Path(a.out) if a.out else default_out(spec)
    if a.dry_run:
        from .case import build
        case = build(spec, 0)
        print(f"{spec.path}: ok: {spec.name}, {spec.total_cases} cases ({spec.sampling}, seed {spec.seed}), "
              f"tier {spec.tier}, {len(spec.dispersions)} dispersions ({len(spec.dims)} random numbers), "
              f"batches of {spec.batch_cases}; results would go to {out}")
        for d in spec.dispersions:
            print(f"  {d.name:<24} {d.how:<7} {d.dist.kind:<11} {', '.join(d.paths)}")
        print("  case 0: " + ", ".join(f"{k} = {v:.6g}" if isinstance(v, float) else f"{k} = {v}"
                                       for k, v in case.draws.items()))
        return 0
    r = run_campaign(spec, out, a.engine, a.workers, a.scheduler, a.resume, a.quiet, a.connect_timeout,
                     check_spec=True)
    if r.lost:
        print(f"marsis: error: {r.lost} after {r.ran} of {r.cases} cases: the finished batches are kept in "
              f"{r.out_dir}; `{resume_command(a, r.out_dir)}` runs the rest", file=sys.stderr)
        return 1
    print(f"campaign {spec.name}: {r.ran} cases run in {r.wall_s:.1f} s ({r.failed} failed to run, "
          f"{r.passed} passed every requirement); results in {r.out_dir}")
    if r.interrupted:
        print(f"interrupted: the finished batches are kept; `{resume_command(a, r.out_dir)}` runs the rest")
        return r.interrupted
    return 0


def cmd_report(a) -> int:
    from .report import write_report
    f = write_report(results_dir(a.dir), Path(a.out) if a.out else None, a.target, a.confidence)
    print(f"wrote {f}")
    return 0


def cmd_rerun(a) -> int:
    from .rerun import rerun
    return rerun(results_dir(a.dir), a.case, Path(a.out) if a.out else None, quiet=a.quiet)


def cmd_booms(a) -> int:
    """``marsis campaign booms``: the booms' share of the pointing error (:mod:`.boom_share`)."""
    import json
    from .boom_share import boom_share, markdown_lines
    from .spec import CampaignSpec
    if a.cases < 0:
        raise ParameterError(f"--cases = {a.cases}: allowed 0 or more")
    if a.json and not Path(a.json).resolve().parent.is_dir():
        raise ParameterError(f"--json {a.json}: its directory {Path(a.json).resolve().parent} does not exist")
    spec = CampaignSpec.load(spec_file(a.spec))
    res = boom_share(spec, a.cases)
    print("\n".join(markdown_lines(res)))
    if a.json:
        Path(a.json).write_text(json.dumps(res, indent=1))
        print(f"wrote {a.json}")
    return 0


def cmd_worst(a) -> int:
    """``marsis campaign worst``: the search (:func:`.worst.search`) and its limit, printed."""
    import os
    from ..workspace import root
    check_engine_options(a)
    from .spec import CampaignSpec
    from .worst import search
    spec = CampaignSpec.load(spec_file(a.spec))
    if a.popsize < 1 or a.maxiter < 0:
        raise ParameterError(f"--popsize = {a.popsize}, --maxiter = {a.maxiter}: allowed >= 1 and >= 0")
    out = Path(a.out) if a.out else root() / "campaigns" / f"{spec.name}_worst"
    workers = a.workers or max(os.cpu_count() or 1, 1)
    for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(var, "1")
    from .engines import EngineLost
    try:
        r = search(spec, a.metric, out, a.engine, workers, a.scheduler, a.popsize, a.maxiter, a.seed,
                   not a.unconstrained, a.refine, connect_timeout_s=a.connect_timeout)
    except EngineLost as exc:
        import sys
        print(f"marsis: error: {exc}: the cases evaluated so far are kept in {out} (a search is not resumed: "
              f"run it again with another --out)", file=sys.stderr)
        return 1
    print(f"worst case of {a.metric}: {r.value:.6g} (case {r.case}, {r.evaluations} cases, {r.wall_s:.1f} s); "
          f"results in {out}")
    if r.limit:
        L = r.limit
        unit = "deg" if L["output"] == "pitch" else "m"
        what = "zero net momentum" if L["zero_sum"] else "no momentum constraint"
        per = f"one level per {L['step_s']:g} s control period" if L["step_s"] else "over the profile's levels"
        print(f"  physical limit (linear program, {what}, {per}): {L['limit']:.6g} {unit} = 1.0000")
        if L["step_s"]:
            print(f"  the same program over the search's {len(r.draws)} levels: {L['limit_over_levels']:.6g} {unit} "
                  f"= {L['levels_fraction']:.4f} of the limit")
        if L["limit_profile_nonlinear"] is not None:
            print(f"  the limit's profile on the nonlinear plant: {L['limit_profile_nonlinear']:.6g} {unit} = "
                  f"{L['limit_profile_fraction']:.4f} of the limit")
        if L["doublet"] is not None:
            print(f"  the paper's doublet:  {L['doublet']:.6g} {unit} = {L['doublet_fraction']:.4f} of the limit")
        print(f"  the search's worst:   {L['search']:.6g} {unit} = {L['search_fraction']:.4f} of the limit")
    if r.limit:
        print("  levels: " + ", ".join(f"{v:+.3f}" for v in r.draws.values()))
    else:
        print("  draws: " + ", ".join(f"{k} = {v:.6g}" if isinstance(v, float) else f"{k} = {v}"
                                      for k, v in r.draws.items()))
    return 0


def engine_options(r) -> None:
    """Where the cases run: the options of ``campaign run`` and ``campaign worst``."""
    r.add_argument("--engine", choices=("local", "dask"), default="local",
                   help="local: threads of this process, each with a case process (default); dask: a "
                        "distributed.LocalCluster, or the scheduler of --scheduler")
    r.add_argument("--scheduler", help="address of a running Dask scheduler (with --engine dask)")
    r.add_argument("--connect-timeout", type=float, default=10.0, metavar="S",
                   help="how long the scheduler of --scheduler has to answer [s] (default 10)")
    r.add_argument("--workers", type=int, help="workers (default: the machine's cores)")


def add_parsers(sub) -> None:
    """The ``campaign`` command and its five subcommands (argparse, no heavy import)."""
    p = sub.add_parser("campaign", help="Monte Carlo campaigns: run, report, rerun a case, search the worst case",
                       description="Monte Carlo campaigns: run, report, rerun a case, search the worst case")
    cs = p.add_subparsers(dest="campaign_cmd", required=True, metavar="SUBCOMMAND")
    r = cs.add_parser("run", help="run the cases of a spec (ros_ws/campaigns/*.yaml)",
                      description="run the cases of a spec (ros_ws/campaigns/*.yaml); the spec names the scenario, "
                                  "and a scenario runs the commands it names (a controller's `command:`): read one "
                                  "you received before you run it")
    r.add_argument("spec", help="campaign spec file, or the name of one in ros_ws/campaigns")
    r.add_argument("--cases", type=int, help="number of cases (default: the spec's)")
    r.add_argument("--out", help="results directory (default: campaigns/<name> in the workspace)")
    engine_options(r)
    r.add_argument("--resume", action="store_true", help="run only the cases the results directory lacks")
    r.add_argument("--dry-run", action="store_true", help="check the spec and show the plan; nothing runs")
    r.add_argument("--quiet", action="store_true", help="no progress lines")
    r.set_defaults(fn="marsis_sim.campaign.cli:cmd_run")
    r = cs.add_parser("report", help="statistics, confidence bounds, worst cases, sensitivities, figures")
    r.add_argument("dir", help="results directory of a campaign")
    r.add_argument("--out", help="report directory (default: DIR/report)")
    r.add_argument("--target", type=float, default=0.9973, help="reliability target for the cases still needed "
                                                                "(default 0.9973)")
    r.add_argument("--confidence", type=float, default=0.95, help="confidence of that target (default 0.95)")
    r.set_defaults(fn="marsis_sim.campaign.cli:cmd_report")
    r = cs.add_parser("rerun", help="replay one case as a ROS run: its bag, its marsis sil verdict, its figures")
    r.add_argument("dir", help="results directory of a campaign")
    r.add_argument("case", type=int, help="case id")
    r.add_argument("--out", help="directory for the bag and figures (default: DIR/rerun/case_<id>)")
    r.add_argument("--quiet", action="store_true", help="no launcher output")
    r.set_defaults(fn="marsis_sim.campaign.cli:cmd_rerun")
    r = cs.add_parser("booms", help="the booms' share of the pointing error: each case beside its twin with the "
                                    "booms held rigid, by the ECSS indices")
    r.add_argument("spec", help="campaign spec file, or the name of one in ros_ws/campaigns")
    r.add_argument("--cases", type=int, default=0, help="dispersed cases beside the nominal one (default 0)")
    r.add_argument("--json", help="also write the numbers to this file (default: none)")
    r.set_defaults(fn="marsis_sim.campaign.cli:cmd_booms")
    r = cs.add_parser("worst", help="search the dispersions' bounds for the worst case (differential evolution)")
    r.add_argument("spec", help="campaign spec file, or the name of one in ros_ws/campaigns")
    r.add_argument("--metric", required=True,
                   help="metric to maximise (a metric path such as axes.pitch.peak_error_deg) or requirement "
                        "margin to minimise (req:<requirement name>)")
    r.add_argument("--out", help="results directory (default: campaigns/<name>_worst in the workspace)")
    engine_options(r)
    r.add_argument("--popsize", type=int, default=10, help="differential evolution's population per dimension")
    r.add_argument("--maxiter", type=int, default=30, help="differential evolution's generations")
    r.add_argument("--seed", type=int, default=None, help="the search's seed (default: the spec's)")
    r.add_argument("--unconstrained", action="store_true",
                   help="drop the spec's worst.zero_sum constraints (e.g. allow a net momentum)")
    r.add_argument("--refine", type=int, default=20, metavar="N",
                   help="iterations of the local refinement after the global search (default 20; 0: none)")
    r.set_defaults(fn="marsis_sim.campaign.cli:cmd_worst")
