"""The plant's rules for the wheel commands of each step (no ROS imports): one place, used by
the plant node (one case) and by the in-process loop (:func:`marsis_sim.simulate.
simulate_batch`, B cases at once).

docs/reference/controller-interface.md: a command with no torques is "no command for this step"
(missing); a missing command holds the last valid one; after ``loop.watchdog_missed_commands``
missing in a row the watchdog commands zero until a valid command comes. An invalid command
(wrong size, not finite, beyond ``loop.command_reject_above_nm``) gets ``loop.invalid_command``:
``stop`` the run, command ``zero``, or ``hold`` the last valid command. Every rejection and
watchdog action is an event ``(step, severity, code, text)`` handed to the case's ``emit``.
"""
from __future__ import annotations

from typing import Callable

import numpy as np

INFO, WARN, ERROR = 0, 1, 2          # marsis_msgs/Event severities


class RunStopped(Exception):
    """``loop.invalid_command = stop``: the plant stops the run (its exit status 4)."""

    EXIT_STATUS = 4


def _nothing(k, severity, code, text) -> None:
    pass


class CommandGates:
    """The command rules of B cases, their state as arrays: ``torques`` takes every case's
    command of one step at once (the usual case, a valid command for each, costs a few array
    operations); each case's result and events are those of its gate alone."""

    def __init__(self, n_wheels: int, topics: list[str], reject_above_nm, max_torque_nm, watchdog_n,
                 policies: list[str], emit: list[Callable] | None = None):
        self.B, self.n_wheels = len(topics), n_wheels
        self.topics, self.policies = list(topics), list(policies)
        self.reject_above_nm = np.broadcast_to(np.asarray(reject_above_nm, dtype=float), (self.B,)).copy()
        self.max_torque_nm = np.broadcast_to(np.asarray(max_torque_nm, dtype=float), (self.B,)).copy()
        self.watchdog_n = np.broadcast_to(np.asarray(watchdog_n), (self.B,)).copy()
        self.emit = list(emit) if emit else [_nothing] * self.B
        self.last_valid = np.zeros((self.B, n_wheels))
        self.missed_in_row = np.zeros(self.B, dtype=int)
        self.watchdog_on = np.zeros(self.B, dtype=bool)

    @classmethod
    def from_loops(cls, lps: list, n_wheels: int, max_torque_nm, topics: list[str]) -> "CommandGates":
        """The gates of :class:`marsis_sim.loop_params.LoopParams` of each case."""
        return cls(n_wheels, topics, [lp.reject_above_nm for lp in lps], max_torque_nm,
                   [lp.watchdog_n for lp in lps], [lp.invalid_policy for lp in lps])

    @classmethod
    def stack(cls, gates: list["CommandGate"]) -> "CommandGates":
        """The gates of several cases as one (each a fresh :class:`CommandGate`)."""
        gs = [g.gates for g in gates]
        return cls(gs[0].n_wheels, [g.topics[0] for g in gs], [g.reject_above_nm[0] for g in gs],
                   [g.max_torque_nm[0] for g in gs], [g.watchdog_n[0] for g in gs], [g.policies[0] for g in gs],
                   [g.emit[0] for g in gs])

    def reason(self, b: int, torques, step: int) -> str | None:
        """Why case b's command is not valid (None: it is)."""
        u = np.asarray(torques, dtype=float)
        if u.size != self.n_wheels:
            return (f"{self.topics[b]} step {step}: motor_torque_nm has {u.size} values, the plant has "
                    f"{self.n_wheels} wheels")
        if not np.all(np.isfinite(u)):
            return (f"{self.topics[b]} step {step}: motor_torque_nm is not finite: {u.tolist()} (allowed: finite "
                    f"values; the plant clips to +/-{self.max_torque_nm[b]} N m)")
        if np.any(np.abs(u) > self.reject_above_nm[b]):
            return (f"{self.topics[b]} step {step}: motor_torque_nm {u.tolist()} is out of range (allowed: "
                    f"|torque| <= loop.command_reject_above_nm = {self.reject_above_nm[b]:g} N m; the plant clips "
                    f"to +/-{self.max_torque_nm[b]} N m)")
        return None

    def torques(self, k: int, U: np.ndarray, present: np.ndarray, steps=None, cases=None) -> tuple[np.ndarray, dict]:
        """The motor torques applied at step k (B, N) for the commands ``U`` (B, N; a row is
        meaningless where ``present`` is False: no command); ``steps``: the step each command
        names (k by default); ``cases``: the cases to judge (the others are left as they are).
        Returns them and ``{case: reason}`` for the cases stopped (``stop`` policy)."""
        U = np.array(U, dtype=float)
        present = np.asarray(present, dtype=bool)
        judge = np.ones(self.B, dtype=bool)
        if cases is not None:
            judge[:] = False
            judge[np.asarray(cases, dtype=int)] = True
        valid = (present & judge & np.isfinite(U).all(axis=1)
                 & (np.abs(U) <= self.reject_above_nm[:, None]).all(axis=1))
        if (self.watchdog_on & valid).any():
            for b in np.nonzero(self.watchdog_on & valid)[0]:
                self.emit[b](k, INFO, "watchdog_recovered", "a valid command again: the watchdog releases")
        self.missed_in_row[valid] = 0
        self.watchdog_on[valid] = False
        self.last_valid[valid] = U[valid]
        stopped = {}
        for b in np.nonzero(judge & ~valid)[0]:
            if not present[b]:
                self.missed_in_row[b] += 1
                if self.missed_in_row[b] >= self.watchdog_n[b]:
                    if not self.watchdog_on[b]:
                        self.watchdog_on[b] = True
                        self.emit[b](k, WARN, "watchdog_zero", f"{self.missed_in_row[b]} commands missing in a "
                                     f"row (loop.watchdog_missed_commands = {self.watchdog_n[b]}): wheel torques zeroed")
                    U[b] = 0.0
                else:
                    U[b] = self.last_valid[b]
                continue
            why = self.reason(b, U[b], k if steps is None else int(steps[b]))
            policy = self.policies[b]
            if policy == "stop":
                self.emit[b](k, ERROR, "invalid_command", f"{why}; loop.invalid_command = stop: the run stops")
                stopped[b] = why
                continue
            self.emit[b](k, WARN, "invalid_command", f"{why}; loop.invalid_command = {policy}: "
                         + ("zero torque" if policy == "zero" else "last valid command held"))
            U[b] = 0.0 if policy == "zero" else self.last_valid[b]
        return U, stopped


class CommandGate:
    """The command rules of one case (the plant node's): :class:`CommandGates` of one."""

    def __init__(self, n_wheels: int, topic: str, reject_above_nm: float, max_torque_nm: float, watchdog_n: int,
                 policy: str, emit: Callable | None = None):
        self.gates = CommandGates(n_wheels, [topic], reject_above_nm, max_torque_nm, watchdog_n, [policy],
                                  [emit or _nothing])
        self.n_wheels = n_wheels

    @classmethod
    def from_loop(cls, lp, n_wheels: int, max_torque_nm: float, topic: str = "/marsis/wheel_cmd",
                  emit=None) -> "CommandGate":
        """The gate of :class:`marsis_sim.loop_params.LoopParams`."""
        return cls(n_wheels, topic, lp.reject_above_nm, max_torque_nm, lp.watchdog_n, lp.invalid_policy, emit)

    def torque(self, k: int, torques, step: int | None = None) -> np.ndarray:
        """The motor torques applied at step k for a command's ``torques`` (None or empty:
        missing; ``step``: the step the command names, k by default). :class:`RunStopped`
        (with the reason) for an invalid command under the ``stop`` policy."""
        present = torques is not None and len(torques) > 0
        if present and len(torques) != self.n_wheels:           # (a row of another size: judged alone)
            why = self.gates.reason(0, torques, k if step is None else step)
            return self._invalid(k, why)
        U = np.asarray(torques, dtype=float).reshape(1, -1) if present else np.zeros((1, self.n_wheels))
        out, stopped = self.gates.torques(k, U, np.array([present]), None if step is None else [step])
        if stopped:
            raise RunStopped(stopped[0])
        return out[0]

    def _invalid(self, k: int, why: str) -> np.ndarray:
        g = self.gates
        policy = g.policies[0]
        if policy == "stop":
            g.emit[0](k, ERROR, "invalid_command", f"{why}; loop.invalid_command = stop: the run stops")
            raise RunStopped(why)
        g.emit[0](k, WARN, "invalid_command", f"{why}; loop.invalid_command = {policy}: "
                  + ("zero torque" if policy == "zero" else "last valid command held"))
        return np.zeros(self.n_wheels) if policy == "zero" else g.last_valid[0].copy()

    @property
    def emit(self):
        return self.gates.emit[0]

    @emit.setter
    def emit(self, f) -> None:
        self.gates.emit[0] = f

    @property
    def last_valid(self) -> np.ndarray:
        return self.gates.last_valid[0]
