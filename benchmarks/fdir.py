"""The wheels' FDIR judged as FDIR is judged (``make bench``, or ``python -m benchmarks.fdir``
alone into the last results): the shipped campaigns ``fdir_wheel_failures`` (a failure of each
kind on each wheel at a dispersed time and size: the detection probability per kind, with its
confidence interval, and the detection times) and ``fdir_false_alarms`` (1000 nominal runs on
the flown sensors: the false-alarm rate's bound per run and per hour) and
``safe_mode_acquisition`` (from any attitude and a tumble of up to 2 deg/s per axis: how often,
and how fast, safe mode acquires the Sun), and the wall time each took. ``tools/gen_docs.py`` writes the page the documentation quotes from these."""
from __future__ import annotations

import json
import subprocess
import sys
import tempfile
from pathlib import Path

from benchmarks import ROOT
from benchmarks.campaign import findings, run

SPECS = ("fdir_wheel_failures", "fdir_false_alarms", "safe_mode_acquisition")


def main() -> dict:
    from marsis_sim.campaign.report import build_report
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        for name in SPECS:
            d = Path(tmp) / name
            wall = run(ROOT / "ros_ws" / "campaigns" / f"{name}.yaml", d)
            rep = build_report(d)
            out[name] = {"wall_s": wall, "fdir": rep.get("fdir"), "safe_mode": rep.get("safe_mode"),
                         "findings": findings(d)}
            fa = (rep.get("fdir") or {}).get("false_alarms")
            sm = rep.get("safe_mode")
            said = (f"false alarms {fa['events']} in {fa['hours']:.1f} h, per hour at most "
                    f"{fa['per_hour_upper95']:.3g} (95 %)" if fa else
                    f"the Sun acquired in {sm['acquired']} of {sm['cases']}" if sm else "")
            print(f"  {name}: {rep['cases']} cases in {wall:.1f} s; {said}")
    out["commit"] = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "HEAD"], capture_output=True,
                                   text=True).stdout.strip()
    return out


if __name__ == "__main__":
    from benchmarks import use_installed_packages
    use_installed_packages()
    if sys.argv[1:]:
        raise SystemExit("usage: python -m benchmarks.fdir")
    f = ROOT / "benchmarks" / "results" / "latest.json"
    res = json.loads(f.read_text()) if f.is_file() else {}
    res["fdir"] = main()
    f.write_text(json.dumps(res, indent=1, default=float))
    print(f"wrote the FDIR findings into {f}")
