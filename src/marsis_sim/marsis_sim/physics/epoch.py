"""The mission epoch: ROS time = epoch + simulation time (no ROS imports).

Simulation time t starts at 0 at the epoch; every message stamp, ``/clock`` and so every bag
log time is ``epoch + t`` in whole nanoseconds, so that bags show a real date. The epoch is
``epoch_utc`` (timing.yaml, or a scenario's ``epoch_utc``), an ISO 8601 UTC instant; the
plant's ``t_start_s`` (its step 0) and the orbit's ``t_periapsis_s`` count from it (the paper
scenario starts at 0 and passes periapsis at 50 s, the middle of its 100 s). Integer nanoseconds throughout: taking the epoch off a stamp gives back
exactly the simulation-time stamp, and the in-process loop samples at the same floats.
"""
from __future__ import annotations

from datetime import datetime, timezone

import numpy as np

from ..params import ParameterError


def epoch_ns(text: str | None) -> int:
    """Nanoseconds since 1970 of an ISO 8601 UTC instant (``2005-06-17T00:00:00Z``); 0 if None."""
    if text is None:
        return 0
    if not isinstance(text, str):
        raise ParameterError(f"parameter 'epoch_utc' = {text!r}: allowed an ISO 8601 UTC time, "
                             f"e.g. 2005-06-17T00:00:00Z")
    try:
        t = datetime.fromisoformat(text.replace("Z", "+00:00"))
    except ValueError:
        raise ParameterError(f"parameter 'epoch_utc' = {text!r}: allowed an ISO 8601 UTC time, "
                             f"e.g. 2005-06-17T00:00:00Z") from None
    if t.tzinfo is None or t.utcoffset().total_seconds() != 0:
        raise ParameterError(f"parameter 'epoch_utc' = {text!r}: must be UTC (end it with Z)")
    ns = int((t - datetime(1970, 1, 1, tzinfo=timezone.utc)).total_seconds()) * 1_000_000_000 + t.microsecond * 1000
    if not 0 <= ns < 2**31 * 1_000_000_000:
        raise ParameterError(f"parameter 'epoch_utc' = {text!r}: allowed 1970..2038 (builtin_interfaces/Time)")
    return ns


def sim_ns(t_s: float) -> int:
    """A simulation time [s] in whole nanoseconds, as stamps carry it."""
    return int(round(t_s * 1e9))


def sim_ns_array(t_s) -> np.ndarray:
    """:func:`sim_ns` of each of many times [s], as int64 (the same integers: numpy's product and
    round-half-to-even are Python's, and the times are below 2**53 ns)."""
    return np.rint(np.asarray(t_s, dtype=float) * 1e9).astype(np.int64)


def ros_parts(t_s: float, epoch: int = 0) -> tuple[int, int]:
    """``(sec, nanosec)`` of the ROS time of simulation time ``t_s``."""
    return divmod(epoch + sim_ns(t_s), 1_000_000_000)


def sim_parts(sec: int, nanosec: int, epoch: int = 0) -> tuple[int, int]:
    """``(sec, nanosec)`` of simulation time from a ROS-time stamp."""
    return divmod(sec * 1_000_000_000 + nanosec - epoch, 1_000_000_000)
