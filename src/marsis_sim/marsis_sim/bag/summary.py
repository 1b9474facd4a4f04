"""The short summary of a run, computed from its bag."""
from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import run_record
from .reader import BagError

WHL = "/marsis/wheels"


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
    run: str = ""                 # how the run ended, from the bag's run record
    vehicle: str = ""             # the parameter set that ran and its cost in realism (the run record)

    def text(self) -> str:
        e = self.peak_error_deg
        return "\n".join([
            "MARSIS run summary",
            f"  duration        : {self.duration_s:.3f} s simulated, {self.steps} steps",
            *([f"  vehicle         : {self.vehicle}"] if self.vehicle else []),
            "  peak |attitude error| vs LVLH (Z-X-Y Euler):",
            *(f"    {ax:<5}: {e[ax]:.6f} deg  ({e[ax] * 3600:.2f} arcsec)" for ax in ("roll", "pitch", "yaw")),
            f"  peak wheel momentum: {self.peak_wheel_momentum_nms:.4f} N m s ({self.peak_wheel_name} wheel)",
            f"  bag             : {self.bag}",
            *([f"  run             : {self.run}"] if self.run else []),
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
    from .dataset import open_bag
    bag = open_bag(bag_dir)
    ATT = bag.attitude_topic
    if ATT not in bag or not len(bag[ATT]):
        raise BagError(f"{bag_dir}: no {ATT} messages to summarise "
                       f"(topics: {', '.join(sorted(bag.topics)) or 'none'})")
    if bag.damage and not incomplete:
        incomplete = bag.damage
    att = bag[ATT]
    peak = np.rad2deg(np.max(np.abs(np.column_stack([att["roll_rad"], att["pitch_rad"], att["yaw_rad"]])), axis=0))
    if WHL in bag and len(bag[WHL]):
        h, names = np.abs(bag[WHL]["momentum_nms"]), list(bag[WHL]["wheel_names"][0])
    else:
        h, names = np.zeros((1, 1)), ["-"]
    i = int(np.argmax(np.max(h, axis=0)))
    t = att.t
    return RunSummary(Path(bag_dir), float(t[-1] - t[0]), len(att) - 1,
                      {"roll": peak[0], "pitch": peak[1], "yaw": peak[2]},
                      float(h.max()), names[i] if i < len(names) else str(i), incomplete,
                      stats.text() if (stats := loop_stats(bag_dir)) else "", run_record.describe(bag.run),
                      run_record.describe_vehicle(bag.run.get("vehicle")))


@dataclass
class LoopStats:
    """The plant's stepping statistics, as its ``run complete`` log line states them."""

    steps: int
    simulated_s: float
    wall_s: float             # from the first step to the last
    steps_per_s: float
    late: int                 # real-time runs: commands for an earlier step, missing ones
    missing: int
    stale: int

    def text(self) -> str:
        return (f"{self.steps} steps in {self.wall_s:.2f} s wall ({self.steps_per_s:.4g} steps/s); "
                f"late {self.late}, missing {self.missing}, stale {self.stale}")


_RUN_COMPLETE = re.compile(r"run complete: (\d+) steps, ([\d.]+) s simulated in ([\d.]+) s wall "
                           r"\(([\d.eE+-]+) steps/s\); late=(\d+) missing=(\d+) stale=(\d+)")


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
    return LoopStats(int(m[1]), float(m[2]), float(m[3]), float(m[4]), int(m[5]), int(m[6]), int(m[7]))
