"""The ``marsis`` command: front door of the MARSIS workspace.

    marsis launch SCENARIO.yaml [--out DIR] [--domain-id N] [--quiet] [--layout L]   run a scenario, print a summary
    marsis check SCENARIO.yaml                                 its pre-flight check alone
    marsis summary BAG                                         summary of a recorded bag
    marsis info BAG                                            what ros2 bag info prints
    marsis analyze BAG [BAG ...] [--json FILE]                 metrics of each run
    marsis plot BAG [BAG ...] [--out DIR] [--field /T.F]       figures (paper Figures 2-8 and more)
    marsis export BAG --csv DIR                                one CSV per topic
    marsis report [--out DIR] [--rerun]                        the paper beside the project (Markdown)
    marsis sil [--controller CMD] [--scenario S] [--requirements R] [--faults F]   SIL verdict
    marsis play BAG [--rate R] [--start S] [--duration D] [--topics T ...] [--loop]
    marsis modes [--json FILE] [--params FILE]                 boom and vehicle modes beside Tables 1-4
    marsis calibrate [--set S] [--out FILE]                    fit the booms to Table 2
    marsis audit [--json FILE]                                 the paper-consistency audit
"""
from __future__ import annotations

import argparse
import sys

from .params import ParameterError


def cmd_launch(a) -> int:
    from .bag.summary import summarize
    from .launch import Scenario, run_scenario
    sc = Scenario.load(a.scenario, a.out)
    if a.layout:
        sc.layout = a.layout
    res = run_scenario(sc, a.domain_id, show_progress=not a.quiet)
    if res.code == 0 and "recorder" not in sc.nodes:
        print(f"run complete; no recorder in this scenario, so no bag to summarise "
              f"(node logs in {res.bag_dir / 'launch'})")
    elif res.code == 0:
        print(summarize(res.bag_dir).text())
        print(f"  wall time       : {res.wall_s:.2f} s")
    return res.code


def cmd_check(a) -> int:
    from .launch import Scenario
    sc = Scenario.load(a.scenario)
    nodes = ", ".join(f"{n} ({len(spec.params)} files)" for n, spec in sc.nodes.items())
    print(f"{a.scenario}: ok: {sc.name}, {round(sc.duration_s / sc.step_s)} steps of {sc.step_s} s, "
          f"{sc.mode}; nodes {nodes}")
    return 0


def cmd_summary(a) -> int:
    from .bag.summary import summarize
    print(summarize(a.bag).text())
    return 0


def cmd_info(a) -> int:
    from .bag.dataset import open_bag
    from .bag.info import info_text
    print(info_text(open_bag(a.bag)))
    return 0


def cmd_export(a) -> int:
    from .bag.dataset import open_bag
    from .bag.export import export_csv
    bag = open_bag(a.bag)
    files = export_csv(bag, a.csv, a.topics)
    print(f"wrote {len(files)} CSV files to {a.csv}" + (f" ({bag.damage})" if bag.damage else ""))
    return 0


def cmd_modes(a) -> int:
    import json
    from pathlib import Path
    from .analysis.vehicle_report import vehicle_report
    from .physics.structure.report import boom_report
    booms_text, booms_json = boom_report(Path(a.params) if a.params else None)
    vehicle_text, vehicle_json = vehicle_report()
    if a.json:
        Path(a.json).write_text(json.dumps({**booms_json, **vehicle_json}))
        print(f"wrote {a.json}")
    print(booms_text)
    print()
    print(vehicle_text)
    return 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="marsis", description="MARSIS flexible-spacecraft simulator")
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("launch", help="run a scenario (nodes as processes; see --layout)")
    p.add_argument("scenario")
    p.add_argument("--out", help="directory for the bag (default: the scenario's out_dir)")
    p.add_argument("--domain-id", type=int, default=None, help="ROS_DOMAIN_ID (default: a free one)")
    p.add_argument("--quiet", action="store_true", help="no progress lines while the run steps")
    p.add_argument("--layout", choices=("processes", "composed"), default=None,
                   help="processes: every node its own process; composed: the simulator's nodes "
                        "(plant, disturbance, recorder, faults) in one, the flight software in its "
                        "own (default: the scenario's 'layout', else processes)")
    p.set_defaults(fn=cmd_launch)
    p = sub.add_parser("check", help="pre-flight check of a scenario (keys, duration, files) without running it")
    p.add_argument("scenario")
    p.set_defaults(fn=cmd_check)
    p = sub.add_parser("summary", help="print the summary of a recorded bag")
    p.add_argument("bag")
    p.set_defaults(fn=cmd_summary)
    p = sub.add_parser("info", help="files, size, duration, counts, types and QoS of a bag (as ros2 bag info)")
    p.add_argument("bag")
    p.set_defaults(fn=cmd_info)
    from .analysis.analyze_cli import add_parser as add_analyze
    add_analyze(sub)
    from .analysis.plots import add_parser as add_plot
    add_plot(sub)
    from .nodes.player_node import add_parser as add_play
    add_play(sub)
    from .analysis.report import add_parser as add_report
    add_report(sub)
    from .sil.harness import add_parser as add_sil
    add_sil(sub)
    p = sub.add_parser("export", help="one CSV per topic with flattened field names")
    p.add_argument("bag")
    p.add_argument("--csv", required=True, metavar="DIR", help="directory for the CSV files")
    p.add_argument("--topics", nargs="+", help="only these topics (default: all)")
    p.set_defaults(fn=cmd_export)
    from .physics.structure.report import cmd_calibrate
    p = sub.add_parser("modes", help="Table 1 and the calibrated booms' modes beside Table 2")
    p.add_argument("--json", help="also write {'dipole': [...Hz], 'monopole': [...Hz]} here")
    p.add_argument("--params", help="boom parameter file (default: ros_ws/config/booms_calibrated.yaml)")
    p.set_defaults(fn=cmd_modes)
    from .analysis.audit import cmd_audit
    p = sub.add_parser("audit", help="every number of Tables 2-4 and the text beside the project's, per parameter set")
    p.add_argument("--json", help="also write the audit (rows, spectra, runs, bounds) here")
    p.set_defaults(fn=cmd_audit)
    p = sub.add_parser("calibrate", help="fit the boom models to Table 2, write booms_calibrated.yaml")
    p.add_argument("--out", help="output file (default: the set's file in ros_ws/config)")
    p.add_argument("--set", default="physical", choices=("physical", "paper_replica"),
                   help="physical: converged chain -> booms_calibrated.yaml; paper_replica: one "
                        "lumped-mass element per segment -> booms_paper_replica.yaml")
    p.set_defaults(fn=cmd_calibrate)
    ap.add_argument("--debug", action="store_true", help="show the traceback of an error")
    a = ap.parse_args(argv)
    from .bag.reader import BagError
    import signal

    def interrupted(signum, _frame):
        raise KeyboardInterrupt(signum)
    for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):   # whatever was inherited (a script's
        signal.signal(sig, interrupted)                          # background job ignores SIGINT)
    try:
        return a.fn(a)
    except KeyboardInterrupt as exc:
        signum = exc.args[0] if exc.args and isinstance(exc.args[0], int) else signal.SIGINT
        print(f"marsis: interrupted by {signal.Signals(signum).name}", file=sys.stderr)
        return 128 + signum
    except (ParameterError, BagError, FileNotFoundError, FileExistsError, RuntimeError) as exc:
        if a.debug:
            raise
        print(f"marsis: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:      # output piped into head & co.
        sys.stderr.close()
        return 0


if __name__ == "__main__":
    sys.exit(main())
