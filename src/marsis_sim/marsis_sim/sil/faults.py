"""Faults injected between the flight software and the plant, reproducible from a seed (no ROS).

A scenario's ``faults:`` mapping (all keys optional):

    seed: 1                                  # every random draw comes from (seed, step) alone
    command_delay_steps: 0                   # the plant gets at step k the command for step k - N
    command_drop: {probability: 0.0, steps: []}          # dropped: the plant sees no command
    command_corrupt: {steps: [], value: nan, wheel: 0}   # value: nan | inf | out_of_range
    sensor:                                  # what the controller sees; the truth is recorded beside
      attitude_noise_rad: 0.0                # white, per axis, small rotation of q_lvlh_to_body
      attitude_bias_rad: [0, 0, 0]
      rate_noise_rad_s: 0.0                  # white, per axis, on both body rates
      rate_bias_rad_s: [0, 0, 0]
    wheel_failure: {wheel: pitch, from_s: 30.0, kind: stuck}   # in the plant (stuck | no_torque)

The plant and the flight software are unchanged: the fault node sits on their topics. Its
logic is :class:`FaultInjector`, which the in-process loop (:func:`marsis_sim.simulate.
simulate`) applies the same way: one implementation for both tiers.
"""
from __future__ import annotations

import functools
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from ..params import ParameterError, check_number

BLOCK = 256                  # steps of draws made at once


@functools.lru_cache(maxsize=4096)          # (a campaign's batch: 2 streams per case, ~6 KB a block)
def _block(seed: int, block: int, stream: int, kind: str) -> np.ndarray:
    rng = np.random.default_rng([seed, block, stream])
    a = rng.random((BLOCK, 1)) if kind == "uniform" else rng.standard_normal((BLOCK, 3))
    a.flags.writeable = False
    return a


FAULT_KEYS = ("seed", "command_delay_steps", "command_drop", "command_corrupt", "sensor", "wheel_failure")
CORRUPT_VALUES = {"nan": float("nan"), "inf": float("inf"), "out_of_range": 1.0e6}
OUT_OF_RANGE_NM = CORRUPT_VALUES["out_of_range"]


def _num(d: Mapping, key: str, where: str, lo: float, hi: float, default: float, kind=float):
    return check_number(d.get(key, default), f"faults.{where}{key}", lo, hi, kind)


def _vec3(d: Mapping, key: str, where: str) -> np.ndarray:
    v = d.get(key, [0.0, 0.0, 0.0])
    if not isinstance(v, (list, tuple)) or len(v) != 3 or not all(
            isinstance(x, (int, float)) and not isinstance(x, bool) and abs(x) <= 1.0 for x in v):
        raise ParameterError(f"faults.{where}{key} = {v!r}: allowed three numbers in [-1, 1]")
    return np.array(v, dtype=float)


def _keys(d, allowed, where):
    if not isinstance(d, Mapping):
        raise ParameterError(f"faults{where}: must be a mapping")
    for k in d:
        if k not in allowed:
            raise ParameterError(f"faults{where}: unknown key '{k}': known: {', '.join(allowed)}")


@dataclass(frozen=True)
class FaultPlan:
    seed: int = 0
    delay_steps: int = 0
    drop_probability: float = 0.0
    drop_steps: frozenset = frozenset()
    corrupt_steps: frozenset = frozenset()
    corrupt_value: str = "nan"
    corrupt_wheel: int = 0
    attitude_noise_rad: float = 0.0
    attitude_bias_rad: np.ndarray = field(default_factory=lambda: np.zeros(3))
    rate_noise_rad_s: float = 0.0
    rate_bias_rad_s: np.ndarray = field(default_factory=lambda: np.zeros(3))

    @classmethod
    def from_dict(cls, f: Mapping | None) -> "FaultPlan":
        """The plan of a ``faults:`` mapping (``wheel_failure`` goes to the plant)."""
        f = f or {}
        _keys(f, FAULT_KEYS, "")
        drop = f.get("command_drop") or {}
        _keys(drop, ("probability", "steps"), ".command_drop")
        cor = f.get("command_corrupt") or {}
        _keys(cor, ("steps", "value", "wheel"), ".command_corrupt")
        sen = f.get("sensor") or {}
        _keys(sen, ("attitude_noise_rad", "attitude_bias_rad", "rate_noise_rad_s", "rate_bias_rad_s"), ".sensor")
        value = cor.get("value", "nan")
        if value not in CORRUPT_VALUES:
            raise ParameterError(f"faults.command_corrupt.value = {value!r}: allowed {', '.join(CORRUPT_VALUES)}")
        steps = lambda d, w: frozenset(_steps(d.get("steps", []), w))  # noqa: E731
        return cls(_num(f, "seed", "", 0, 2**32 - 1, 0, int), _num(f, "command_delay_steps", "", 0, 100000, 0, int),
                   _num(drop, "probability", "command_drop.", 0.0, 1.0, 0.0), steps(drop, "command_drop"),
                   steps(cor, "command_corrupt"), value, _num(cor, "wheel", "command_corrupt.", 0, 63, 0, int),
                   _num(sen, "attitude_noise_rad", "sensor.", 0.0, 1.0, 0.0), _vec3(sen, "attitude_bias_rad", "sensor."),
                   _num(sen, "rate_noise_rad_s", "sensor.", 0.0, 1.0, 0.0), _vec3(sen, "rate_bias_rad_s", "sensor."))

    @property
    def passes_commands(self) -> bool:
        """Whether every command reaches the plant as the controller sent it."""
        return not (self.delay_steps or self.drop_probability > 0 or self.drop_steps or self.corrupt_steps)

    @property
    def sensor_active(self) -> bool:
        return bool(self.attitude_noise_rad or self.rate_noise_rad_s or self.attitude_bias_rad.any()
                    or self.rate_bias_rad_s.any())

    def draws(self, k: int, stream: int, kind: str) -> np.ndarray:
        """Step k's draws for one purpose (``kind``: "uniform", one number; "normal", three):
        the same whatever the message timing or the tier. They come in blocks of
        :data:`BLOCK` steps from ``default_rng([seed, block, stream])`` (one generator per
        block, not per step: a generator costs ~25 us to make)."""
        b, i = divmod(k, BLOCK)
        return _block(self.seed, b, stream, kind)[i]

    def dropped(self, k: int) -> bool:
        return k in self.drop_steps or (self.drop_probability > 0 and
                                        float(self.draws(k, 1, "uniform")[0]) < self.drop_probability)

    def command_for(self, k: int, history: Mapping[int, list]) -> tuple[list | None, str]:
        """What the plant receives at step k: torques (None: no command) and the fault applied
        ('' none, 'delay', 'drop', 'corrupt'). ``history``: the controller's commands by step."""
        src = k - self.delay_steps
        u = history.get(src) if src >= 0 else None
        if self.dropped(k):
            return None, "drop"
        if u is None:
            return None, "delay" if self.delay_steps else "missing"
        u = list(u)
        if k in self.corrupt_steps:
            if self.corrupt_wheel >= len(u):
                raise ParameterError(f"faults.command_corrupt.wheel = {self.corrupt_wheel}: allowed 0..{len(u) - 1}")
            u[self.corrupt_wheel] = CORRUPT_VALUES[self.corrupt_value]
            return u, "corrupt"
        return u, "delay" if self.delay_steps else ""

    def sensed(self, k: int, q_lvlh_to_body: np.ndarray, omega_rad_s: np.ndarray):
        """(q, delta omega) the controller sees at step k: q rotated by bias + noise (a small
        rotation vector in body axes), and the rate error to add to both body rates
        (:func:`sensed_batch`, for one plan)."""
        q, dw = sensed_batch([self], k, np.asarray(q_lvlh_to_body, dtype=float)[None])
        return q[0], dw[0]


INFO = 0                              # marsis_msgs/Event.INFO


class FaultInjector:
    """What the fault node does for one run, without ROS: what the controller sees of the
    truth at step k, and what the plant receives of the controller's command for step k.
    ``emit(k, severity, code, text)`` gets each fault applied, as the node's events."""

    def __init__(self, plan: FaultPlan, emit=None):
        self.plan = plan
        self.emit = emit or (lambda k, severity, code, text: None)
        self.history: dict[int, list] = {}
        self.told_delay = False

    def sensed(self, k: int, q_lvlh_to_body, q_mci_to_body, omega_body_mci_rad_s, omega_body_lvlh_rad_s):
        """``(q_lvlh_to_body, q_mci_to_body, omega_body_mci, omega_body_lvlh, (roll, pitch,
        yaw))`` the controller sees at step k, or None when no sensor fault is set. Tells the
        command delay at step 0. (:func:`sense_attitude`, for one case.)"""
        self.tell(k)
        if not self.plan.sensor_active:
            return None
        a = lambda v: np.asarray(v, dtype=float)[None]        # noqa: E731
        q_lb, q_mb, w_mci, w_lvlh, euler = sense_attitude([self.plan], k, a(q_lvlh_to_body), a(q_mci_to_body),
                                                          a(omega_body_mci_rad_s), a(omega_body_lvlh_rad_s))
        return q_lb[0], q_mb[0], w_mci[0], w_lvlh[0], tuple(euler[0].tolist())

    def tell(self, k: int) -> None:
        """The command delay, told at step 0."""
        if k == 0 and self.plan.delay_steps and not self.told_delay:
            self.told_delay = True
            self.emit(k, INFO, "fault_delay", f"commands delayed by {self.plan.delay_steps} steps")

    def command(self, k: int, torques) -> list | None:
        """What the plant receives at step k of the controller's command for step k (a list of
        floats), None for no command (dropped, or not yet delayed)."""
        self.history[k] = list(torques)
        u, fault = self.plan.command_for(k, self.history)
        self.history.pop(k - self.plan.delay_steps - 1, None)
        if fault == "drop":
            self.emit(k, INFO, "fault_drop", f"command for step {k} dropped")
        elif fault == "corrupt":
            self.emit(k, INFO, "fault_corrupt", f"command for step {k} corrupted to {u}")
        return u


class PlanBatch:
    """The fault plans of B cases, their sensor constants stacked and their draws taken a
    block at a time for all cases (each row the values :meth:`FaultPlan.draws` gives)."""

    def __init__(self, plans: list[FaultPlan]):
        self.plans = plans
        self.bias = np.array([p.attitude_bias_rad for p in plans])
        self.noise = np.array([p.attitude_noise_rad for p in plans])[:, None]
        self.rate_bias = np.array([p.rate_bias_rad_s for p in plans])
        self.rate_noise = np.array([p.rate_noise_rad_s for p in plans])[:, None]
        self._blocks: dict = {}

    def draws(self, k: int, stream: int) -> np.ndarray:
        b, i = divmod(k, BLOCK)
        a = self._blocks.get((b, stream))
        if a is None:
            a = np.stack([_block(p.seed, b, stream, "normal") for p in self.plans], axis=1)
            self._blocks = {key: v for key, v in self._blocks.items() if key[0] == b}
            self._blocks[(b, stream)] = a
        return a[i]


def sensed_batch(plans, k: int, q_lvlh_to_body: np.ndarray):
    """``(q, delta omega)`` of B cases at step k (B, 4 and B, 3), each with its own plan
    (``plans``: a list, or a :class:`PlanBatch` to keep): q turned by the rotation vector
    bias + noise, written out element by element (the transcendental functions from
    :mod:`math`), so a case's numbers do not depend on B."""
    import math
    from ..physics.batch import quat_product
    pb = plans if isinstance(plans, PlanBatch) else PlanBatch(plans)
    rv = pb.bias + pb.noise * pb.draws(k, 2)
    ang = np.sqrt(rv[:, 0] * rv[:, 0] + rv[:, 1] * rv[:, 1] + rv[:, 2] * rv[:, 2])
    turn = ang != 0
    axis = rv / np.where(turn, ang, 1.0)[:, None]
    norm = np.sqrt(axis[:, 0] * axis[:, 0] + axis[:, 1] * axis[:, 1] + axis[:, 2] * axis[:, 2])
    axis = axis / np.where(turn, norm, 1.0)[:, None]
    half = (0.5 * ang).tolist()
    s, c = np.array([math.sin(x) for x in half]), np.array([math.cos(x) for x in half])
    dq = np.column_stack([axis * s[:, None], c])
    q = np.where(turn[:, None], quat_product(q_lvlh_to_body, dq), q_lvlh_to_body)
    dw = pb.rate_bias + pb.rate_noise * pb.draws(k, 3)
    return q, dw


def sense_attitude(plans: list[FaultPlan], k: int, q_lvlh_to_body, q_mci_to_body, omega_mci, omega_lvlh):
    """What B controllers see at step k: ``(q_lvlh_to_body, q_mci_to_body, omega_body_mci,
    omega_body_lvlh, euler (roll, pitch, yaw))``, each (B, ...)."""
    from ..physics.batch import euler_zxy, quat_product
    qs, dw = sensed_batch(plans, k, q_lvlh_to_body)
    q = q_lvlh_to_body
    q_ml = quat_product(q_mci_to_body, np.column_stack([-q[:, 0], -q[:, 1], -q[:, 2], q[:, 3]]))   # q_mci_to_lvlh
    return qs, quat_product(q_ml, qs), omega_mci + dw, omega_lvlh + dw, euler_zxy(qs)


def _steps(v, where) -> list[int]:
    if not isinstance(v, (list, tuple)) or not all(isinstance(x, int) and not isinstance(x, bool) and x >= 0
                                                   for x in v):
        raise ParameterError(f"faults.{where}.steps = {v!r}: allowed a list of step indices >= 0")
    return list(v)
