"""What several benchmarks share: one run of a shipped scenario, the loop's speed from it, and
where and when the benchmarks ran."""
from __future__ import annotations

import os
import subprocess
import tempfile
from pathlib import Path

import yaml

from benchmarks import ROOT


def run_shipped(scenario: str, read, without: tuple = (), **changes):
    """One run of a shipped scenario (less the nodes ``without``, its keys ``changes``) in a
    temporary directory: ``read(result)`` of it, while its bag exists."""
    from marsis_sim.launch import Scenario, run_scenario
    sc = yaml.safe_load((ROOT / f"ros_ws/scenarios/{scenario}.yaml").read_text())
    for n in without:
        sc["nodes"].pop(n)
    sc.update(params_dir=str(ROOT / "ros_ws/config"), **changes)
    with tempfile.TemporaryDirectory() as tmp:
        f = Path(tmp) / "s.yaml"
        f.write_text(yaml.safe_dump(sc))
        res = run_scenario(Scenario.load(f, Path(tmp) / "bags"), quiet=True)
        if res.code:
            raise SystemExit(f"benchmark run failed: {res.message}")
        return read(res)


def loop(step_s: float, duration_s: float, scenario: str = "paper_closed_loop_flex_2pct",
         layout: str = "processes", without: tuple = (), cpu_s: dict | None = None) -> tuple[float, float, float]:
    """One run of ``scenario`` (less the nodes ``without``): its speed-up on real time, its
    steps per second and its fixed cost [s]; ``cpu_s`` gets each forked node's CPU time [s]."""
    from marsis_sim.bag.summary import loop_stats

    def read(res):
        st = loop_stats(res.bag_dir)
        if cpu_s is not None:
            cpu_s.update(res.cpu_s)
        return st.simulated_s / st.wall_s, st.steps / st.wall_s, res.wall_s - st.wall_s
    return run_shipped(scenario, read, without, name=f"bench_{int(round(1 / step_s))}hz", step_s=step_s,
                       duration_s=duration_s, layout=layout)


def machine() -> dict:
    """Where and when the benchmarks ran."""
    import datetime
    import platform
    commit = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "HEAD"], capture_output=True, text=True).stdout.strip()
    dirty = bool(subprocess.run(["git", "-C", str(ROOT), "status", "--porcelain"], capture_output=True,
                                text=True).stdout.strip())
    return {"date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
            "commit": commit, "dirty": dirty, "cores": os.cpu_count(), "python": platform.python_version(),
            "machine": platform.machine()}



def reference_s() -> float:
    """The machine's speed at this moment: the best of three runs of a fixed pure-Python loop
    [s] (lower is faster). A shared machine's speed swings by half or more within minutes; a
    goal's line prints this beside it so that a reader sees the moment it was measured in."""
    import time
    best = float("inf")
    for _ in range(3):
        t = time.perf_counter()
        s = 0
        for i in range(1_000_000):
            s += i * i
        best = min(best, time.perf_counter() - t)
    return best
