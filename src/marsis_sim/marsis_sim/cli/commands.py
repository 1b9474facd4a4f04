"""The small commands of ``marsis`` (the larger ones live beside what they use)."""
from __future__ import annotations


def cmd_launch(a) -> int:
    from ..launch.processes import ForkServer
    server = ForkServer()         # first: it imports the nodes' libraries beside the checks below
    try:
        from ..launch import Scenario
        sc = Scenario.load(scenario_file(a.scenario), a.out)
        if a.layout:
            sc.layout = a.layout
    except BaseException:
        server.discard()
        raise
    from ..bag.summary import summarize
    from ..launch import run_scenario
    res = run_scenario(sc, a.domain_id, show_progress=not a.quiet, fork_server=server)
    if res.code == 0 and "recorder" not in sc.nodes:
        print(f"run complete; no recorder in this scenario, so no bag to summarise "
              f"(node logs in {res.bag_dir / 'launch'})")
    elif res.code == 0:
        print(summarize(res.bag_dir).text())
        print(f"  wall time       : {res.wall_s:.2f} s")
    return res.code


def scenario_file(s: str):
    """A scenario path, or the name of a shipped one (``paper_closed_loop_flex_2pct`` or
    ``...yaml``, from ``ros_ws/scenarios``)."""
    from pathlib import Path
    from ..params import config_dir
    p = Path(s)
    if p.is_file():
        return p
    shipped = config_dir().parent / "scenarios"
    for cand in (shipped / s, shipped / f"{s}.yaml"):
        if "/" not in s and cand.is_file():
            return cand
    if "/" not in s and not s.endswith((".yaml", ".yml")):
        from ..errors import ParameterError
        from ..keycheck import closest
        names = sorted(f.stem for f in shipped.glob("*.yaml"))
        raise ParameterError(f"scenario {s!r}: no such file, and no shipped scenario of that name: "
                             f"{closest(s, names)}shipped: {', '.join(names)}")
    return p            # (Scenario.load says it cannot be read)


def cmd_check(a) -> int:
    from ..launch import Scenario
    sc = Scenario.load(scenario_file(a.scenario))
    nodes = ", ".join(f"{n} ({len(spec.params)} files)" for n, spec in sc.nodes.items())
    print(f"{a.scenario}: ok: {sc.name}, {round(sc.duration_s / sc.step_s)} steps of {sc.step_s:g} s, "
          f"{sc.mode}; nodes {nodes}")
    return 0


def cmd_summary(a) -> int:
    from ..bag.summary import summarize
    print(summarize(a.bag).text())
    return 0


def cmd_info(a) -> int:
    from ..bag.dataset import open_bag
    from ..bag.info import info_text
    print(info_text(open_bag(a.bag)))
    return 0


def cmd_export(a) -> int:
    from ..bag.dataset import open_bag
    from ..bag.export import export_csv
    bag = open_bag(a.bag)
    files = export_csv(bag, a.csv, a.topics)
    print(f"wrote {len(files)} CSV files to {a.csv}" + (f" ({bag.damage})" if bag.damage else ""))
    return 0


def cmd_animate(a) -> int:
    import time
    from pathlib import Path
    from ..visual.animate import animate_bag
    t0 = time.perf_counter()
    src = Path(a.bag).resolve()
    out = Path(a.out) if a.out else Path((src.name if src.is_dir() else src.stem) + ".gif")
    f = animate_bag(a.bag, out, speed=a.speed, fps=a.fps, scale=a.scale)
    print(f"wrote {f} in {time.perf_counter() - t0:.1f} s")
    return 0


def cmd_modes(a) -> int:
    import json
    from pathlib import Path
    if a.mode and not a.plot:
        from ..params import ParameterError
        raise ParameterError("--mode draws a mode: give --plot DIR too")
    if a.plot:
        from ..analysis.mode_plots import plot_modes
        files = plot_modes(a.plot, a.mode)
        print(f"wrote {len(files)} figures to {a.plot}")
    from ..analysis.vehicle_report import vehicle_report
    from ..physics.structure.report import boom_report
    booms_text, booms_json = boom_report(Path(a.params) if a.params else None)
    vehicle_text, vehicle_json = vehicle_report()
    if a.json:
        Path(a.json).write_text(json.dumps({**booms_json, **vehicle_json}))
        print(f"wrote {a.json}")
    if a.markdown:
        Path(a.markdown).write_text(f"```\n{booms_text}\n\n{vehicle_text}\n```\n")
        print(f"wrote {a.markdown}")
    print(booms_text)
    print()
    print(vehicle_text)
    return 0
