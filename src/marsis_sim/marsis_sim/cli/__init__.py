"""The ``marsis`` command: front door of the MARSIS workspace.

Every command and option is declared here, and nothing heavy is imported to do so: each
command's implementation (``module:function``) is imported when it runs, so that ``marsis
--help``, ``marsis check`` and the launcher's own start do not load the analysis stack
(python-control, matplotlib, scipy.signal). :func:`build_parser` is the one source of the CLI
reference.
"""
from __future__ import annotations

import argparse
import importlib
import signal
import sys

DEFAULTS = {"band_arcsec": 1.0, "p2p_deg": 0.002, "fit_delay_s": 10.0, "settle_hold_s": 10.0}


def _command(sub, name: str, fn: str, help: str):
    p = sub.add_parser(name, help=help, description=help)
    p.set_defaults(fn=fn)
    return p


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="marsis", description="MARSIS flexible-spacecraft simulator")
    ap.add_argument("--debug", action="store_true", help="show the traceback of an error")
    from .._version import __version__
    ap.add_argument("--version", action="version", version=f"marsis {__version__}")
    sub = ap.add_subparsers(dest="cmd", required=True, metavar="COMMAND")
    c = "marsis_sim.cli.commands"

    p = _command(sub, "launch", f"{c}:cmd_launch", "run a scenario (nodes as processes; see --layout), print a summary")
    p.add_argument("scenario", help="scenario file, or the name of one in ros_ws/scenarios")
    p.add_argument("--out", help="directory for the bag (default: the scenario's out_dir)")
    p.add_argument("--domain-id", type=int, default=None, help="ROS_DOMAIN_ID (default: a free one)")
    p.add_argument("--quiet", action="store_true", help="no progress lines while the run steps")
    p.add_argument("--layout", choices=("processes", "composed"), default=None,
                   help="processes: every node its own process; composed: the simulator's nodes "
                        "(plant, disturbance, recorder, faults) in one, the flight software in its "
                        "own (default: the scenario's 'layout', else processes)")
    p = _command(sub, "check", f"{c}:cmd_check", "pre-flight check of a scenario (keys, duration, files) without running it")
    p.add_argument("scenario", help="scenario file, or the name of one in ros_ws/scenarios")
    p = _command(sub, "summary", f"{c}:cmd_summary", "print the summary of a recorded bag")
    p.add_argument("bag")
    p = _command(sub, "info", f"{c}:cmd_info", "files, size, duration, counts, types and QoS of a bag (as ros2 bag info)")
    p.add_argument("bag")

    p = _command(sub, "analyze", "marsis_sim.analysis.analyze_cli:cmd_analyze",
                 "per run: peak errors, settling, oscillation fits, wheels, booms, latency")
    p.add_argument("bags", nargs="+", metavar="BAG")
    p.add_argument("--json", help="also write {'runs': [...]} here")
    p.add_argument("--band-arcsec", type=float, default=DEFAULTS["band_arcsec"],
                   help="settling band about zero [arcsec] (default 1)")
    p.add_argument("--p2p-deg", type=float, default=DEFAULTS["p2p_deg"],
                   help="settling peak-to-peak over one period [deg] (default 0.002)")
    p.add_argument("--fit-delay-s", type=float, default=DEFAULTS["fit_delay_s"],
                   help="the oscillation fit starts this long after the disturbance ends [s] (default 10)")
    p.add_argument("--settle-hold-s", type=float, default=DEFAULTS["settle_hold_s"],
                   help="a settling time counts once the signal stayed settled this long [s] (default 10)")
    p.add_argument("--requirements", help="use the settling size and pointing indices of this requirements file "
                                          "(as marsis sil does) and print each run's verdicts against it (the exit "
                                          "status stays 0: marsis sil judges with its exit status)")

    p = _command(sub, "plot", "marsis_sim.analysis.plots:cmd_plot",
                 "PNG figures like the paper's Figures 2-8, wheels, booms, modes, any field")
    p.add_argument("bags", nargs="+", metavar="BAG")
    p.add_argument("--out", default="plots", help="directory for the figures (default: ./plots)")
    p.add_argument("--field", action="append", metavar="/TOPIC.FIELD",
                   help="also plot this field against time (repeatable)")

    p = _command(sub, "animate", f"{c}:cmd_animate",
                 "an animation of a run: the deformed vehicle in 3D beside pitch and tip deflection")
    p.add_argument("bag", metavar="BAG")
    p.add_argument("--out", help="the animation, .gif or .mp4 (default: BAG's name .gif in the current directory; "
                                 "MP4 needs ffmpeg on the PATH, else a GIF is written beside it)")
    p.add_argument("--scale", type=float, help="the booms' deflection drawn this many times (default: the "
                                               "largest tip deflection at a tenth of the dipoles' span)")
    p.add_argument("--speed", type=float, default=10.0,
                   help="simulation seconds per second of animation (default: 10)")
    p.add_argument("--fps", type=float, default=10.0, help="frames per second (default: 10)")

    p = _command(sub, "play", "marsis_sim.nodes.player_node:cmd_play",
                 "republish a bag with its recorded timing and QoS (/clock included)")
    p.add_argument("bag")
    p.add_argument("--rate", type=float, default=1.0, help="playback rate (default 1: recorded timing)")
    p.add_argument("--start", type=float, default=0.0, help="start this many seconds into the bag")
    p.add_argument("--duration", type=float, default=None, help="play this many seconds of the bag")
    p.add_argument("--topics", nargs="+", help="only these topics (default: all but /rosout, "
                                               "/parameter_events and the recorder's status)")
    p.add_argument("--loop", action="store_true", help="start over at the end, until Ctrl-C")
    p.add_argument("--clock-hz", type=float, default=40.0,
                   help="rate of the generated /clock when the bag has none (default 40)")
    p.add_argument("--wait-for-subscribers", type=float, default=0.0, metavar="S",
                   help="wait up to S seconds until every topic has a subscriber before playing")
    p.add_argument("--delay", type=float, default=0.0, help="sleep this long before playing [s]")

    p = _command(sub, "report", "marsis_sim.analysis.report:cmd_report",
                 "run (or reuse) the paper's scenarios; one Markdown report beside the paper")
    p.add_argument("--out", default="report", help="directory of the report, its bags and figures (default ./report)")
    p.add_argument("--rerun", action="store_true", help="run the scenarios again even if their bags are there")
    p.add_argument("--quiet", action="store_true", help="no progress lines while the runs step")

    p = _command(sub, "sil", "marsis_sim.sil.harness:cmd_sil",
                 "test a controller against the plant: requirements, faults, a verdict")
    p.add_argument("--controller", help="the controller's command line (default: the shipped marsis_adcs); "
                                        "it gets --ros-args ... appended, see docs/reference/controller-interface.md")
    p.add_argument("--scenario", help="scenario file (default: paper_closed_loop_flex_2pct.yaml)")
    p.add_argument("--requirements", help="requirements file (default: ros_ws/requirements/paper_closed_loop.yaml)")
    p.add_argument("--faults", help="faults file (a 'faults:' mapping)")
    p.add_argument("--out", help="directory for the bag (default: ./bags)")
    p.add_argument("--json", help="also write the verdict here")
    p.add_argument("--quiet", action="store_true", help="no launcher output")

    p = _command(sub, "export", f"{c}:cmd_export", "one CSV per topic with flattened field names")
    p.add_argument("bag")
    p.add_argument("--csv", required=True, metavar="DIR", help="directory for the CSV files")
    p.add_argument("--topics", nargs="+", help="only these topics (default: all)")
    p = _command(sub, "modes", f"{c}:cmd_modes", "Table 1 and the calibrated booms' modes beside Table 2; vehicle modes")
    p.add_argument("--json", help="also write {'dipole': [...Hz], 'monopole': [...Hz], ...} here")
    p.add_argument("--markdown", help="also write the tables as Markdown here (the documentation's page)")
    p.add_argument("--plot", metavar="DIR", help="also draw the vehicle's modes and the booms' own modes as PNG "
                                                 "figures here")
    p.add_argument("--mode", type=int, action="append", metavar="K",
                   help="with --plot: this vehicle mode (as Table 2 counts them, 10 = the first flexible; "
                        "repeatable; default: the first 12 flexible)")
    p.add_argument("--params", help="boom parameter file (default: ros_ws/config/booms_calibrated.yaml)")
    p = _command(sub, "audit", "marsis_sim.analysis.audit:cmd_audit",
                 "every number of Tables 2-4 and the text beside the project's, per parameter set")
    p.add_argument("--json", help="also write the audit (rows, spectra, runs, bounds) here")
    p.add_argument("--markdown", help="also write the audit as Markdown here (the documentation's page)")
    from ..campaign.cli import add_parsers as add_campaign      # (argparse only: no heavy import)
    add_campaign(sub)
    from .telecommand import add_parser as add_tc
    add_tc(sub, _command)
    p = _command(sub, "budget", "marsis_sim.physics.vehicle.bus_sets:cmd_budget",
                 "the bus's mass budget, the predictive and calibrated buses built from it")
    p.add_argument("--write", action="store_true",
                   help="write both buses into vehicle.yaml and vehicle_calibrated.yaml")
    p.add_argument("--markdown", help="also write the budget and both buses as Markdown here")
    p = _command(sub, "calibrate", "marsis_sim.physics.structure.report:cmd_calibrate",
                 "fit the boom models to Table 2, write booms_calibrated.yaml")
    p.add_argument("--out", help="output file (default: the set's file in ros_ws/config)")
    p.add_argument("--set", default="chain", choices=("chain", "paper_replica"),
                   help="chain: the converged chain (the predictive and calibrated sets) -> booms_calibrated.yaml; "
                        "paper_replica: one "
                        "lumped-mass element per segment -> booms_paper_replica.yaml")
    return ap


def subcommands(parser: argparse.ArgumentParser | None = None, prefix: tuple = ()):
    """Every command of ``marsis`` (subcommands too): ``(words, parser)``, in order."""
    parser = parser or build_parser()
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, p in action.choices.items():
                words = prefix + (name,)
                if any(isinstance(a, argparse._SubParsersAction) for a in p._actions):
                    yield from subcommands(p, words)
                else:
                    yield words, p


def exit_with(code: int) -> None:
    """End the process with ``code``, the status of a command that has finished.

    A Ctrl-C that lands while the interpreter shuts down (its threads joined, its files
    closed) changes nothing any more: the stop signals are ignored first. And CPython run with
    ``-m`` kills itself with SIGINT at exit (status -2, not ``code``) when a KeyboardInterrupt
    ever ended code run from a string (``exec``/``eval``: every dataclass and namedtuple is
    made so), even one caught and handled: a Ctrl-C during an import did that to an
    interrupted ``marsis report``, which said so and exited -2 instead of 130. That flag is
    reset at the start of every string evaluation, so one harmless evaluation clears it."""
    for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
        signal.signal(sig, signal.SIG_IGN)
    eval("None")              # clears CPython's 'unhandled KeyboardInterrupt' flag (run_eval_code_obj)
    sys.exit(code)


def main(argv=None) -> int:
    a = build_parser().parse_args(argv)

    def interrupted(signum, _frame):
        raise KeyboardInterrupt(signum)
    for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):   # whatever was inherited (a script's
        signal.signal(sig, interrupted)                          # background job ignores SIGINT)
    from ..bag.reader import BagError
    from ..errors import ParameterError          # (not params: numpy would load before any command)
    try:
        module, func = a.fn.split(":")
        return getattr(importlib.import_module(module), func)(a)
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
