"""The short summary of a run, computed from its bag."""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .reader import decoded

ATT, WHL = "/marsis/attitude", "/marsis/wheels"


@dataclass
class RunSummary:
    bag: Path
    duration_s: float
    steps: int                    # integration steps (states published minus one)
    peak_error_deg: dict          # |roll|, |pitch|, |yaw| peaks vs LVLH [deg]
    peak_wheel_momentum_nms: float
    peak_wheel_name: str

    def text(self) -> str:
        e = self.peak_error_deg
        return "\n".join([
            "MARSIS run summary",
            f"  duration        : {self.duration_s:.3f} s simulated, {self.steps} steps",
            "  peak |attitude error| vs LVLH (Z-X-Y Euler):",
            *(f"    {ax:<5}: {e[ax]:.6f} deg  ({e[ax] * 3600:.2f} arcsec)" for ax in ("roll", "pitch", "yaw")),
            f"  peak wheel momentum: {self.peak_wheel_momentum_nms:.4f} N m s ({self.peak_wheel_name} wheel)",
            f"  bag             : {self.bag}",
        ])


def summarize(bag_dir: str | Path) -> RunSummary:
    msgs = decoded(bag_dir, topics=[ATT, WHL])
    att = msgs.get(ATT, [])
    if not att:
        raise ValueError(f"bag {bag_dir} has no {ATT} messages")
    t = np.array([m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec for m in att])
    eul = np.array([[m.roll_rad, m.pitch_rad, m.yaw_rad] for m in att])
    peak = np.rad2deg(np.max(np.abs(eul), axis=0))
    h = np.array([list(m.momentum_nms) for m in msgs.get(WHL, [])]) if msgs.get(WHL) else np.zeros((1, 1))
    i = int(np.argmax(np.max(np.abs(h), axis=0)))
    names = list(msgs[WHL][0].wheel_names) if msgs.get(WHL) else ["-"]
    return RunSummary(Path(bag_dir), float(t[-1] - t[0]), len(att) - 1,
                      {"roll": peak[0], "pitch": peak[1], "yaw": peak[2]},
                      float(np.max(np.abs(h))), names[i] if i < len(names) else str(i))
