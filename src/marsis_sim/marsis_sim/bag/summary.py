"""The short summary of a run, computed from its bag."""
from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .reader import BagError, channels, decoded

ATT, WHL = "/marsis/attitude", "/marsis/wheels"


@dataclass
class RunSummary:
    bag: Path
    duration_s: float
    steps: int                    # integration steps (states published minus one)
    peak_error_deg: dict          # |roll|, |pitch|, |yaw| peaks vs LVLH [deg]
    peak_wheel_momentum_nms: float
    peak_wheel_name: str
    incomplete: str = ""          # why the bag is not the whole run ("" when it is)
    loop: str = ""                # the plant's stepping statistics, from the run's launch log

    def text(self) -> str:
        e = self.peak_error_deg
        return "\n".join([
            "MARSIS run summary",
            f"  duration        : {self.duration_s:.3f} s simulated, {self.steps} steps",
            "  peak |attitude error| vs LVLH (Z-X-Y Euler):",
            *(f"    {ax:<5}: {e[ax]:.6f} deg  ({e[ax] * 3600:.2f} arcsec)" for ax in ("roll", "pitch", "yaw")),
            f"  peak wheel momentum: {self.peak_wheel_momentum_nms:.4f} N m s ({self.peak_wheel_name} wheel)",
            f"  bag             : {self.bag}",
            *([f"  stepping        : {self.loop}"] if self.loop else []),
            *([f"  INCOMPLETE      : {self.incomplete}"] if self.incomplete else []),
        ])


def summarize(bag_dir: str | Path) -> RunSummary:
    """The summary of a bag directory or a bare ``.mcap``; a bag left unclosed by a killed
    recorder is recovered first (everything up to its last complete chunk) and flagged."""
    from .repair import needs_repair, repair
    incomplete = ""
    if Path(bag_dir).is_dir() and needs_repair(bag_dir):
        n = repair(bag_dir)
        incomplete = f"the recorder did not close it; recovered {n} messages, its last chunk is lost"
    elif Path(bag_dir).is_dir() and any(Path(bag_dir).glob("*.mcap.damaged")):
        incomplete = "recovered from a recorder that did not close it; its last chunk is lost"
    msgs = decoded(bag_dir, topics=[ATT, WHL])
    att = msgs.get(ATT, [])
    if not att:
        raise BagError(f"{bag_dir}: no {ATT} messages to summarise "
                       f"(topics: {', '.join(sorted(channels(bag_dir))) or 'none'})")
    t = np.array([m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec for m in att])
    eul = np.array([[m.roll_rad, m.pitch_rad, m.yaw_rad] for m in att])
    peak = np.rad2deg(np.max(np.abs(eul), axis=0))
    h = np.array([list(m.momentum_nms) for m in msgs.get(WHL, [])]) if msgs.get(WHL) else np.zeros((1, 1))
    i = int(np.argmax(np.max(np.abs(h), axis=0)))
    names = list(msgs[WHL][0].wheel_names) if msgs.get(WHL) else ["-"]
    return RunSummary(Path(bag_dir), float(t[-1] - t[0]), len(att) - 1,
                      {"roll": peak[0], "pitch": peak[1], "yaw": peak[2]},
                      float(np.max(np.abs(h))), names[i] if i < len(names) else str(i), incomplete,
                      stats.text() if (stats := loop_stats(bag_dir)) else "")


@dataclass
class LoopStats:
    """The plant's stepping statistics, as its ``run complete`` log line states them."""

    steps: int
    simulated_s: float
    wall_s: float             # from the first step to the last
    steps_per_s: int
    late: int                 # real-time runs: commands for an earlier step, missing ones
    missing: int
    stale: int

    def text(self) -> str:
        return (f"{self.steps} steps in {self.wall_s:.2f} s wall ({self.steps_per_s} steps/s); "
                f"late {self.late}, missing {self.missing}, stale {self.stale}")


_RUN_COMPLETE = re.compile(r"run complete: (\d+) steps, ([\d.]+) s simulated in ([\d.]+) s wall "
                           r"\((\d+) steps/s\); late=(\d+) missing=(\d+) stale=(\d+)")


def loop_stats(bag: str | Path) -> LoopStats | None:
    """From the plant's log in the bag's ``launch/`` directory (None without one)."""
    bag = Path(bag)
    log = (bag if bag.is_dir() else bag.parent) / "launch" / "plant.log"
    try:
        m = _RUN_COMPLETE.search(log.read_text(errors="replace"))
    except OSError:
        return None
    if not m:
        return None
    return LoopStats(int(m[1]), float(m[2]), float(m[3]), int(m[4]), int(m[5]), int(m[6]), int(m[7]))
