"""The scene node's cost to the loop: the paper's closed loop at 10 Hz, every node its own
process, with and without the scene node, in interleaved pairs (a pair runs back to back, so
that a change of the machine's load hits both alike); the goal is a speed with the scene of
at least 95 % of the speed without it, as the median over the pairs. Beside it, from each
node's CPU time (the fork server's ``wait4``), what the scene costs in CPU: its own, and the
other nodes' extra (the plant's samples, the recorder's three more messages a frame)."""
from __future__ import annotations

import statistics

PAIRS = 9
GOAL = 0.95


def _run(with_scene: bool, duration_s: float = 200.0) -> tuple[float, dict]:
    """Steps per second of one run, and each node's CPU time [s]."""
    from benchmarks.runs import loop
    cpu: dict = {}
    rate = loop(0.1, duration_s, without=() if with_scene else ("scene",), cpu_s=cpu)[1]
    return rate, cpu


def animation(goal_s: float = 30.0) -> dict:
    """``marsis animate``'s cost for the paper's closed loop of 100 s (its default speed-up,
    10 x: 101 frames), the bag made now."""
    import tempfile
    import time
    from pathlib import Path
    from benchmarks import ROOT
    from marsis_sim.launch import Scenario, run_scenario
    from marsis_sim.visual.animate import animate_bag
    with tempfile.TemporaryDirectory() as tmp:
        res = run_scenario(Scenario.load(ROOT / "ros_ws/scenarios/paper_closed_loop_flex_2pct.yaml",
                                         Path(tmp) / "bags"), quiet=True)
        if res.code:
            raise SystemExit(f"benchmark run failed: {res.message}")
        t0 = time.perf_counter()
        animate_bag(res.bag_dir, Path(tmp) / "a.gif", say=lambda *a: None)
        wall = time.perf_counter() - t0
    print(f"  marsis animate, the paper's closed loop (100 s, 10x, 101 frames): {wall:.1f} s "
          f"(goal under {goal_s:g} s: {'met' if wall < goal_s else 'NOT met'})")
    return {"animate_100s_s": wall, "goal_s": goal_s, "met": wall < goal_s}


def main() -> dict:
    on, off, ratios, scene_cpu, cpu_on, cpu_off = [], [], [], [], [], []
    for i in range(PAIRS):
        first_on = i % 2 == 0                  # alternate which runs first
        a = _run(first_on)
        b = _run(not first_on)
        (r_on, c_on), (r_off, c_off) = (a, b) if first_on else (b, a)
        on.append(r_on)
        off.append(r_off)
        ratios.append(r_on / r_off)
        scene_cpu.append(c_on.get("scene", float("nan")))
        cpu_on.append(sum(v for k, v in c_on.items() if k != "scene"))
        cpu_off.append(sum(c_off.values()))
    med = statistics.median(ratios)
    extra = statistics.median(a - b for a, b in zip(cpu_on, cpu_off))
    share = statistics.median(s / (s + c) for s, c in zip(scene_cpu, cpu_on))
    print(f"  scene node on / off, {PAIRS} interleaved pairs (10 Hz, 200 s, processes): median speed ratio "
          f"{med:.3f} (pairs {min(ratios):.2f}-{max(ratios):.2f}; {statistics.median(on):.0f} vs "
          f"{statistics.median(off):.0f} steps/s); goal >= {GOAL}: {'met' if med >= GOAL else 'NOT met'}")
    print(f"  its CPU, median of the runs: the scene {statistics.median(scene_cpu):.2f} s ({100 * share:.1f} % of the "
          f"run's), the other nodes {extra:+.2f} s (of {statistics.median(cpu_off):.2f} s without it)")
    return {"pairs": PAIRS, "steps_s_on": on, "steps_s_off": off, "ratios": ratios, "median_ratio": med,
            "scene_cpu_s": scene_cpu, "others_cpu_on_s": cpu_on, "cpu_off_s": cpu_off,
            "scene_cpu_share": share, "others_extra_cpu_s": extra,
            "goal": GOAL, "met": med >= GOAL, "animation": animation()}


if __name__ == "__main__":
    # the scene's part again, into the last make bench's JSON (marked with when and where)
    import json
    from benchmarks import ROOT, use_installed_packages
    use_installed_packages()
    from benchmarks.runs import machine
    f = ROOT / "benchmarks" / "results" / "latest.json"
    res = json.loads(f.read_text())
    res["scene"] = {**main(), "measured": machine()}
    f.write_text(json.dumps(res, indent=1, default=float))
    print(f"wrote the scene's part into {f}")
