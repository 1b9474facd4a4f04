"""``marsis tc``: a telecommand by hand to the flight software of a running simulation.

It finds the run's ``ROS_DOMAIN_ID`` from the launcher's lock (the one run of this machine, or
the one named with ``--run``), checks the telecommand with the flight software's own rules
(``marsis_adcs.modes``, loaded by name: the simulator never imports the flight software) and
calls ``/marsis/adcs/telecommand``. The answer is printed: accepted (exit 0) or refused with the
software's reason (exit 1); the run goes on either way. Bad input is one line, exit 2.
"""
from __future__ import annotations

import importlib
import os
import sys

from ..errors import ParameterError


def find_run(name: str | None, domain_id: int | None) -> dict:
    """The live run to talk to (ParameterError naming what is there when it is not one)."""
    from ..launch.domain import live_runs
    runs = live_runs()
    if domain_id is not None:
        for r in runs:
            if r.get("domain_id") == domain_id:
                return r
        return {"domain_id": domain_id}            # (a run started by hand: trust the user)
    if name is not None:
        hit = [r for r in runs if r.get("scenario") == name]
        if len(hit) == 1:
            return hit[0]
        have = ", ".join(f"{r.get('scenario', '?')} (domain {r.get('domain_id')})" for r in runs) or "none"
        raise ParameterError(f"--run {name}: {'no' if not hit else 'more than one'} run of that name; "
                             f"running now: {have}")
    if len(runs) == 1:
        return runs[0]
    if not runs:
        raise ParameterError("no marsis run is running on this machine (marsis launch one first)")
    have = ", ".join(f"{r.get('scenario', '?')} (domain {r.get('domain_id')})" for r in runs)
    raise ParameterError(f"{len(runs)} runs are running: name one with --run NAME or --domain-id N: {have}")


def request_dict(a) -> dict:
    """The telecommand of the command line, as the flight software spells it."""
    d: dict = {"command": a.command}
    args = list(a.args or [])
    if a.command == "set_mode":
        if len(args) != 1:
            raise ParameterError("set_mode: give the mode: nadir, inertial or safe")
        d["mode"] = args[0]
    elif a.command == "slew":
        try:
            d["target_q_mci_to_body"] = [float(x) for x in args]
        except ValueError:
            raise ParameterError(f"slew: the target is four numbers x y z w, got {' '.join(args)}") from None
    elif a.command == "fdir":
        if len(args) != 2 or args[1] not in ("enable", "disable"):
            raise ParameterError("fdir: give the function and enable or disable, e.g. fdir wheels disable")
        d["function"], d["enable"] = args[0], args[1] == "enable"
    elif args:
        raise ParameterError(f"{a.command}: takes no arguments, got {' '.join(args)}")
    return d


def cmd_tc(a) -> int:
    modes = importlib.import_module("marsis_adcs.modes")        # the flight software's vocabulary
    if a.command not in modes.COMMANDS:
        from ..keycheck import closest
        raise ParameterError(f"telecommand {a.command!r}: {closest(a.command, list(modes.COMMANDS))}allowed "
                             f"{', '.join(modes.COMMANDS)}")
    d = request_dict(a)
    try:
        modes.Telecommand.from_dict(d, "telecommand")
    except ValueError as exc:
        raise ParameterError(str(exc)) from None
    run = find_run(a.run, a.domain_id)
    os.environ["ROS_DOMAIN_ID"] = str(run["domain_id"])
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    import rclpy
    from marsis_msgs.srv import Telecommand
    rclpy.init(args=[])
    node = rclpy.create_node("marsis_tc")
    try:
        cli = node.create_client(Telecommand, a.service)
        if not cli.wait_for_service(timeout_sec=a.timeout):
            raise ParameterError(f"no flight software answers {a.service} on domain {run['domain_id']} "
                                 f"(run {run.get('scenario', '?')}) within {a.timeout:g} s")
        req = Telecommand.Request(command=d["command"], mode=d.get("mode", ""),
                                  target_q_mci_to_body=d.get("target_q_mci_to_body", []),
                                  function=d.get("function", ""), enable=bool(d.get("enable", False)))
        fut = cli.call_async(req)
        rclpy.spin_until_future_complete(node, fut, timeout_sec=a.timeout)
        if not fut.done():
            raise ParameterError(f"{a.service}: no answer within {a.timeout:g} s")
        res = fut.result()
    finally:
        node.destroy_node()
        rclpy.shutdown()
    where = f"run {run.get('scenario', '?')}, domain {run['domain_id']}"
    if res.accepted:
        print(f"accepted ({where}; mode {res.mode}): it runs at the flight software's next step")
        return 0
    print(f"refused ({where}; mode {res.mode}): {res.reason}", file=sys.stderr)
    return 1


def add_parser(sub, command) -> None:
    p = command(sub, "tc", "marsis_sim.cli.telecommand:cmd_tc",
                "send a telecommand by hand to a running simulation's flight software")
    p.add_argument("command", help="set_mode | slew | unload | fdir")
    p.add_argument("args", nargs="*", help="set_mode: nadir|inertial|safe; slew: x y z w (the target "
                                           "q_mci_to_body); fdir: wheels enable|disable")
    p.add_argument("--run", help="the run's scenario name (default: the one run of this machine)")
    p.add_argument("--domain-id", type=int, default=None, help="the run's ROS_DOMAIN_ID instead")
    p.add_argument("--service", default="/marsis/adcs/telecommand", help="the service (default: %(default)s)")
    p.add_argument("--timeout", type=float, default=5.0, help="seconds to wait for the answer (default 5)")
