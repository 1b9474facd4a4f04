"""The flight software's modes and telecommands (no ROS).

Modes: ``nadir`` (the paper's nadir hold), ``inertial`` (hold an attitude fixed in inertial
space, e.g. the high-gain antenna to Earth), ``slew`` (an eigenaxis slew to an inertial target
or back to nadir, :mod:`.guidance`), ``safe`` (Sun acquisition on the thrusters, the sun
sensors and the gyros, :mod:`.safe_mode`). ``standby`` and ``fault`` are the node's: no
attitude yet, or an input refused.

Telecommands (each a mapping, from the ground by hand or from the on-board timeline):

    {command: set_mode, mode: nadir | inertial | safe}
    {command: slew, target_q_mci_to_body: [x, y, z, w]}       # then inertial at the target
    {command: unload}                                          # a wheel off-loading, now
    {command: fdir, function: wheels, enable: true | false}

What each mode accepts (anything else is refused, with the reason, and changes nothing):

    nadir:    set_mode inertial | safe, slew, unload, fdir
    inertial: set_mode nadir (a slew back to nadir) | safe, slew, unload, fdir
    slew:     set_mode safe, fdir               (a slew runs to its end)
    safe:     set_mode nadir (once the Sun is acquired: a slew to nadir), fdir

The timeline (``timeline`` in the parameters, a name-keyed mapping since ROS parameters hold
no list of mappings: ``{tc_000: {at_s: 300.0, command: slew, ...}, ...}``) runs each command
at the first step at or after its time, in time order. Every transition is an event.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Mapping

from .config import ConfigError
from .guidance import SlewLimits, unit_quaternion

COMMANDS = {"set_mode": ("mode",), "slew": ("target_q_mci_to_body",), "unload": (), "fdir": ("function", "enable")}
SET_MODES = ("nadir", "inertial", "safe")
FDIR_FUNCTIONS = ("wheels",)
ACCEPTS = {"nadir": {"set_mode:inertial", "set_mode:safe", "slew", "unload", "fdir"},
           "inertial": {"set_mode:nadir", "set_mode:safe", "slew", "unload", "fdir"},
           "slew": {"set_mode:safe", "fdir"},
           "safe": {"set_mode:nadir", "fdir"}}


@dataclass(frozen=True)
class Telecommand:
    command: str
    mode: str = ""
    target_q_mci_to_body: tuple = ()
    function: str = ""
    enable: bool = True
    at_s: float | None = None            # a timeline's: when

    @classmethod
    def from_dict(cls, d: Mapping, where: str = "telecommand") -> "Telecommand":
        """A telecommand from its mapping; ConfigError naming ``where`` and the key."""
        if not isinstance(d, Mapping):
            raise ConfigError(f"{where} = {d!r}: allowed a mapping with 'command' ({', '.join(COMMANDS)})")
        cmd = d.get("command")
        if cmd not in COMMANDS:
            raise ConfigError(f"{where}.command = {cmd!r}: allowed {', '.join(COMMANDS)}")
        allowed = set(COMMANDS[cmd]) | {"command", "at_s"}
        for k in d:
            if k not in allowed:
                raise ConfigError(f"{where}: unknown key '{k}' for command {cmd}: allowed "
                                  f"{', '.join(sorted(allowed - {'command'}))}")
        for k in COMMANDS[cmd]:
            if k not in d:
                raise ConfigError(f"{where}.{k}: required by command {cmd}")
        at = d.get("at_s")
        if at is not None and (isinstance(at, bool) or not isinstance(at, (int, float)) or not math.isfinite(at)
                               or at < 0):
            raise ConfigError(f"{where}.at_s = {at!r}: allowed a time >= 0 [s]")
        kw: dict = {"command": cmd, "at_s": None if at is None else float(at)}
        if cmd == "set_mode":
            if d["mode"] not in SET_MODES:
                raise ConfigError(f"{where}.mode = {d['mode']!r}: allowed {', '.join(SET_MODES)}")
            kw["mode"] = d["mode"]
        elif cmd == "slew":
            kw["target_q_mci_to_body"] = unit_quaternion(d["target_q_mci_to_body"], f"{where}.target_q_mci_to_body")
        elif cmd == "fdir":
            if d["function"] not in FDIR_FUNCTIONS:
                raise ConfigError(f"{where}.function = {d['function']!r}: allowed {', '.join(FDIR_FUNCTIONS)}")
            if not isinstance(d["enable"], bool):
                raise ConfigError(f"{where}.enable = {d['enable']!r}: allowed true, false")
            kw["function"], kw["enable"] = d["function"], d["enable"]
        return cls(**kw)

    @property
    def key(self) -> str:
        return f"{self.command}:{self.mode}" if self.command == "set_mode" else self.command

    def text(self) -> str:
        if self.command == "set_mode":
            return f"set_mode {self.mode}"
        if self.command == "slew":
            return "slew to [" + ", ".join(f"{x:.6g}" for x in self.target_q_mci_to_body) + "]"
        if self.command == "fdir":
            return f"fdir {self.function} {'enable' if self.enable else 'disable'}"
        return self.command


def timeline(p: Mapping, duration_s: float | None = None) -> list[Telecommand]:
    """The on-board timeline of the parameters (``timeline``), in time order; ConfigError for a
    command out of order or beyond ``duration_s``."""
    items = p.get("timeline") or {}
    if not isinstance(items, Mapping):
        raise ConfigError(f"parameter 'timeline' = {items!r}: allowed a mapping of named telecommands")
    out = []
    for name in sorted(items):
        tc = Telecommand.from_dict(items[name], f"timeline.{name}")
        if tc.at_s is None:
            raise ConfigError(f"parameter 'timeline.{name}.at_s': required (when it runs) [s]")
        if out and tc.at_s < out[-1].at_s:
            raise ConfigError(f"parameter 'timeline.{name}.at_s' = {tc.at_s:g}: before the command before it "
                              f"({out[-1].at_s:g} s): a timeline is in time order")
        if duration_s is not None and tc.at_s > duration_s:
            raise ConfigError(f"parameter 'timeline.{name}.at_s' = {tc.at_s:g}: beyond the run's "
                              f"{duration_s:g} s")
        out.append(tc)
    return out


@dataclass
class Answer:
    """A telecommand's answer: accepted or not, why not, and the mode it leaves."""

    accepted: bool
    reason: str
    mode: str


@dataclass
class ModeState:
    mode: str = "nadir"
    segments: list = field(default_factory=list)   # a slew's: guidance.Slew and guidance.Spin, in turn
    after: str = ""                       # the mode a slew ends in: inertial | nadir
    target_q_mci_to_body: tuple = ()      # inertial: the attitude held
    sun_acquired: bool = False            # safe mode: the Sun on its axis and the rates low
    log: list = field(default_factory=list)


class ModeManager:
    """The modes' state machine: :meth:`submit` a telecommand (its answer at once, its effect
    at the next step), :meth:`due` the timeline's commands of a step."""

    def __init__(self, p: Mapping, can_safe: str = "", can_unload: str = ""):
        self.limits = SlewLimits.from_dict(p)
        self.plan = timeline(p)
        self.next = 0
        self.state = ModeState()
        self.queue: list[Telecommand] = []
        self.counts = [0, 0]               # telecommands run, refused when their step came
        self.can_safe, self.can_unload = can_safe, can_unload     # "" or why not

    @property
    def mode(self) -> str:
        return self.state.mode

    def check(self, tc: Telecommand, unload_reason: str = "") -> str:
        """Why ``tc`` is refused in the current mode ("" when accepted)."""
        m = self.state.mode
        if tc.key not in ACCEPTS.get(m, set()) and tc.command not in ACCEPTS.get(m, set()):
            ok = sorted(ACCEPTS.get(m, set()))
            return f"refused in mode {m}: it accepts {', '.join(ok) if ok else 'nothing'}"
        if tc.key == "set_mode:safe" and self.can_safe:
            return f"refused: no safe mode here ({self.can_safe})"
        if tc.key == "set_mode:nadir" and m == "safe" and not self.state.sun_acquired:
            return "refused in mode safe: the Sun is not acquired yet (set_mode nadir once it is)"
        if tc.command == "unload" and (self.can_unload or unload_reason):
            return f"refused: {self.can_unload or unload_reason}"
        return ""

    def submit(self, tc: Telecommand, unload_reason: str = "") -> Answer:
        """A telecommand sent by hand: checked against the current mode (and the commands
        already queued), queued for the next step when accepted."""
        why = self.check(tc, unload_reason)
        if not why and self.queue:
            why = "refused: a telecommand is already waiting for the next step"
        if not why:
            self.queue.append(tc)
        return Answer(not why, why, self.state.mode)

    def due(self, t_s: float) -> list[Telecommand]:
        """The commands to run at the step of time ``t_s``: those queued, then the timeline's
        whose time has come."""
        out, self.queue = self.queue, []
        while self.next < len(self.plan) and self.plan[self.next].at_s <= t_s + 1e-9:
            out.append(self.plan[self.next])
            self.next += 1
        return out
