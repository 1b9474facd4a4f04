"""``make bench``: the lock-step loop's speed beside its floor, measured in one run.

1. Floor: a bare two-process rclpy ping-pong (same QoS as the nodes, rclpy's standard
   executor).
2. The full system (plant, ADCS, disturbance, recorder) in lock-step at 10 Hz (step 0.1 s)
   with the flexible and the rigid plant, and at 100 Hz (flexible), on the paper's
   closed-loop scenario: every node its own process, and (flexible) the simulator's nodes
   composed in one process beside the ADCS's (``layout: composed``); and the same loop with
   the flown sensors (the sensors node, its topics, the on-board MEKF) beside the ideal one.
3. The flexible vehicle in process (no ROS) beside the rigid one, and one eigen-solution.
4. Bags: loading a 100 Hz, 100 s bag into numpy beside the raw MCAP read; playback timing.
5. SIL: a `marsis sil` run beside a plain launch of the same scenario.
6. The scene node's cost (benchmarks/scene.py): the loop with and without it, interleaved.
7. Campaigns (benchmarks/campaign.py): the paper's 1109 dispersed cases, what each kind of
   dispersion costs, the shared-plant aggregate rate, Dask against local, the ROS tier.
Prints sim seconds per wall second, steps per second, the loop's step rate as a fraction
of the ping-pong round-trip rate, and the run's fixed cost (the launcher's wall time less the
plant's stepping time: start to the first step plus the last step to exit). Also the pure-library costs that bound the loop, and the
cost of a boom eigen-solution as its mesh grows (dense SVD reduction vs sparse direct).
"""
from __future__ import annotations

import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from benchmarks import ROOT, use_installed_packages
from benchmarks.runs import loop, machine, run_shipped

import numpy as np

use_installed_packages()


def pingpong(n: int = 5000) -> float:
    from marsis_sim.launch import acquire_domain_id
    dom, lock = acquire_domain_id()
    # rclpy's standard SingleThreadedExecutor on both ends: the plain rclpy floor
    env = dict(os.environ, ROS_DOMAIN_ID=str(dom), MARSIS_EXECUTOR="single")
    pong = subprocess.Popen([sys.executable, "-m", "benchmarks.pingpong", "pong"], cwd=ROOT, env=env,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        out = subprocess.run([sys.executable, "-m", "benchmarks.pingpong", "ping", str(n)], cwd=ROOT,
                             env=env, capture_output=True, text=True, timeout=120).stdout
    finally:
        os.killpg(pong.pid, 9)
        pong.wait()
        lock.close()
    return float(re.search(r"PINGPONG ([\d.]+)", out).group(1))


def realtime_latency(duration_s: float = 20.0) -> dict:
    """The paper's closed loop in ``mode: realtime`` (paced to the wall clock, 10 Hz): the
    state-to-command latency's median, p99 and max [s] from its bag, with the late and missing
    commands (the requirement: p99 below 0.05 s; a shared machine's load shows in the max)."""
    from marsis_sim.analysis.run_metrics import analyze, series_from_bag
    from marsis_sim.bag.dataset import open_bag

    def read(res):
        rt = analyze(series_from_bag(open_bag(res.bag_dir)))["realtime"]
        return {"duration_s": duration_s, **rt["command_latency_s"], "missing": rt["missing_commands"],
                "late": rt.get("late_commands")}
    return run_shipped("paper_closed_loop_flex_2pct", read, name="bench_realtime", duration_s=duration_s,
                       mode="realtime")


def library_costs() -> dict:
    from marsis_adcs.allocation import WheelConfig, allocate
    from marsis_adcs.config import load_params_files
    from marsis_adcs.control_law import NadirHoldLaw
    from marsis_sim.params import plant_parameters
    from marsis_sim.physics.plant_model import PlantModel
    model = PlantModel(plant_parameters("predictive"))
    model.prepare(0.1)
    a = load_params_files([ROOT / f"ros_ws/config/{f}.yaml" for f in ("spacecraft", "adcs")])
    law, wheels = NadirHoldLaw.from_dict(a), WheelConfig.from_dict(a)
    n = 2000
    t = time.perf_counter()
    for _ in range(n):
        model.step(0.1, np.zeros(3), np.array([0, 0, 0.33]))
        model.outputs()
    t_plant = (time.perf_counter() - t) / n
    t = time.perf_counter()
    for _ in range(n):
        out = law.compute(np.array([1e-4, 2e-4, 3e-4, 1.0]) / np.linalg.norm([1e-4, 2e-4, 3e-4, 1.0]),
                          np.array([0, 0, 1.2e-3]), 1.2e-3, 0.0)
        allocate(wheels, out.torque_body_nm, np.zeros(3), 0.1)
    t_adcs = (time.perf_counter() - t) / n
    return {"flexible plant step+outputs [us]": t_plant * 1e6, "adcs law+allocation [us]": t_adcs * 1e6}


def flown_vs_ideal(pairs: int = 3) -> dict:
    """The lock-step loop with the flown sensors (the sensors node, the gyro and star tracker
    topics, the flight software's MEKF) beside the same loop on the ideal sensors, run in
    alternation, in both layouts: the medians' ratio of steps per second, and (every node its
    own process) each node's CPU per step [ms], where the flown loop's extra time goes."""
    import statistics
    out = {"pairs": pairs}
    for layout in ("processes", "composed"):
        ideal, flown, cpu = [], [], {"ideal": [], "flown": []}
        for _ in range(pairs):
            for kind, scen, got in (("ideal", "paper_closed_loop_flex_2pct", ideal),
                                    ("flown", "flown_closed_loop_flex_2pct", flown)):
                c: dict = {}
                got.append(loop(0.1, 200.0, scen, layout, cpu_s=c)[1])
                cpu[kind].append(c)
        i, f = statistics.median(ideal), statistics.median(flown)
        per_step = {kind: {n: 1e3 * statistics.median(c[n] for c in runs) / 2000 for n in runs[0]}
                    for kind, runs in cpu.items() if runs and runs[0]}
        out[layout] = {"ideal_steps_s": i, "flown_steps_s": f, "ratio": f / i, "cpu_ms_per_step": per_step}
    return out


def main():
    import json
    from benchmarks import bags, campaign, cli, convergence, fdir, scene, sil, structure, vehicle
    res = {"machine": machine()}
    print("MARSIS benchmarks (one run, side by side; machine load affects all alike)")
    print("Command line:")
    res["cli"] = cli.main()
    print("Boom eigen-solution cost vs mesh:")
    res["structure"] = structure.main(ROOT)
    res["vehicle"] = vehicle.main(ROOT)
    print("Step size:")
    res["convergence"] = convergence.main()
    print("Lock-step loop:")
    res["library_us"] = library_costs()
    for k, v in res["library_us"].items():
        print(f"  {k:<34}: {v:8.1f}")
    pp = res["pingpong_round_trips_s"] = pingpong()
    print(f"  ping-pong floor                   : {pp:8.1f} round trips/s")
    goal, loops = {}, []
    for scen, step_s, dur, layout in (("paper_closed_loop_flex_2pct", 0.1, 200.0, "processes"),
                                      ("paper_closed_loop_flex_2pct", 0.1, 200.0, "composed"),
                                      ("paper_closed_loop_rigid", 0.1, 200.0, "processes"),
                                      ("paper_closed_loop_flex_2pct", 0.01, 30.0, "processes"),
                                      ("paper_closed_loop_flex_2pct", 0.01, 30.0, "composed")):
        rt, rate, fixed = loop(step_s, dur, scen, layout)
        kind = "flexible" if "flex" in scen else "rigid"
        loops.append({"hz": int(round(1 / step_s)), "vehicle": kind, "layout": layout, "steps_s": rate,
                      "x_real_time": rt, "of_pingpong": rate / pp, "fixed_s": fixed})
        print(f"  loop {int(round(1 / step_s)):>3} Hz, {kind:<8}, {layout:<9}: {rate:8.1f} steps/s, "
              f"{rt:7.2f} x real time, {rate / pp:5.2f} of ping-pong; fixed start + shutdown "
              f"{fixed:5.2f} s")
        if kind == "flexible" and step_s == 0.1:
            goal[layout] = rt
    res["loops"] = loops
    res["flown_vs_ideal"] = flown = flown_vs_ideal()
    for layout in ("processes", "composed"):
        f = flown[layout]
        print(f"  flown sensors and on-board estimation against the ideal sensors, {layout} (10 Hz, 200 s, "
              f"{flown['pairs']} pairs side by side): {f['flown_steps_s']:.1f} against {f['ideal_steps_s']:.1f} "
              f"steps/s, ratio {f['ratio']:.2f} (goal at least 0.8: {'met' if f['ratio'] >= 0.8 else 'NOT met'})")
        for kind, nodes in f["cpu_ms_per_step"].items():
            print(f"    CPU per step, {kind}: " + ", ".join(f"{n} {v:.2f} ms" for n, v in sorted(nodes.items())))
    print(f"  goal 50x real time at 10 Hz (flexible, full system): composed {goal['composed']:.1f}x "
          f"{'met' if goal['composed'] >= 50 else 'NOT met'}; every node its own process "
          f"{goal['processes']:.1f}x {'met' if goal['processes'] >= 50 else 'NOT met'} (that layout runs at "
          f"{goal['processes'] * 10 / pp:.2f} of the ping-pong rate: 50x needs a ping-pong of "
          f"{500 / max(goal['processes'] * 10 / pp, 1e-9):.0f} round trips/s)")
    fixed = sorted(loop(0.1, 100.0)[2] for _ in range(5))     # the paper scenario itself, 5 runs
    res["fixed_cost_s"] = fixed
    print(f"  fixed start + shutdown, paper scenario (100 s at 10 Hz), 5 runs: min {fixed[0]:.2f} s, "
          f"median {fixed[2]:.2f} s, max {fixed[-1]:.2f} s (goal 1.5 s in every run: "
          f"{'met' if fixed[-1] <= 1.5 else 'NOT met'})")
    lat = res["realtime_latency_s"] = realtime_latency()
    print(f"  real time (20 s at 10 Hz): command latency median {1e3 * lat['median']:.1f} ms, p99 "
          f"{1e3 * lat['p99']:.1f} ms, max {1e3 * lat['max']:.1f} ms (requirement p99 <= 50 ms: "
          f"{'met' if lat['p99'] <= 0.05 else 'NOT met'}); late {lat['late']}, missing {lat['missing']}")
    print("Scene:")
    res["scene"] = scene.main()
    print("Bags:")
    with tempfile.TemporaryDirectory() as tmp:
        res["bags"] = bags.main(Path(tmp))
    print("SIL:")
    res["sil"] = sil.main()
    print("Campaigns:")
    res["campaigns"] = campaign.main()
    print("FDIR:")
    res["fdir"] = fdir.main()
    print("Report:")
    res["report_s"] = cli.report()
    out = ROOT / "benchmarks" / "results"
    out.mkdir(exist_ok=True)
    (out / "latest.json").write_text(json.dumps(res, indent=1, default=float))
    hist = out / "history.csv"
    new = not hist.exists()
    with open(hist, "a") as fh:
        if new:
            fh.write("date,commit,pingpong,loop_10hz_processes_x,loop_10hz_composed_x,fixed_median_s,"
                     "in_process_closed_x,campaign_1109_s\n")
        m = res["machine"]
        fh.write(f"{m['date']},{m['commit'][:12]},{pp:.0f},{goal['processes']:.1f},{goal['composed']:.1f},"
                 f"{fixed[2]:.2f},{res['vehicle']['in_process_x_real_time'].get('closed flexible (C step)', 0):.0f},"
                 f"{res['campaigns']['paper_1109']['wall_s']:.1f}\n")
    print(f"wrote {out / 'latest.json'} and a line of {hist}")


if __name__ == "__main__":
    main()
