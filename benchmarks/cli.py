"""What a user waits for at the command line: ``marsis --help`` and ``marsis check`` (goal:
under 0.3 s each; neither may load the analysis stack), and a whole ``marsis launch`` of a
2 s scenario timed as a user times it (the front door's wall time) beside the plant's own
stepping time: the difference is the user's fixed cost (goal 1.5 s). The default start (the
nodes forked from the fork server) and ``node_start: exec`` (an interpreter each) alternate,
side by side."""
from __future__ import annotations

import subprocess
import tempfile
import time
from pathlib import Path

import yaml

from benchmarks import ROOT

MARSIS = ROOT / ".venv" / "bin" / "marsis"
GOAL_CLI_S, GOAL_FIXED_S = 0.3, 1.5
RUNS = 7


def timed(cmd: list[str], cwd: Path) -> float:
    t = time.perf_counter()
    r = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    wall = time.perf_counter() - t
    if r.returncode:
        raise SystemExit(f"{' '.join(map(str, cmd))} failed: {r.stdout}{r.stderr}")
    return wall


def main() -> dict:
    from marsis_sim.bag.summary import loop_stats
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)                          # run from elsewhere, as a user does
        scen = ROOT / "ros_ws/scenarios/paper_closed_loop_flex_2pct.yaml"
        for name, cmd in (("marsis --help", [MARSIS, "--help"]), ("marsis check", [MARSIS, "check", scen])):
            t = sorted(timed(cmd, tmp) for _ in range(5))
            out[name] = t[2]
            print(f"  {name:<14}: median {t[2]:.3f} s of 5 (min {t[0]:.3f} s; goal under {GOAL_CLI_S} s: "
                  f"{'met' if t[2] < GOAL_CLI_S else 'NOT met'})")
        sc = yaml.safe_load(scen.read_text())
        fixed = {"fork": [], "exec": []}
        walls = {"fork": [], "exec": []}
        for start in fixed:
            sc.update(name=f"two_s_{start}", duration_s=2.0, params_dir=str(ROOT / "ros_ws/config"),
                      node_start=start)
            (tmp / f"{start}.yaml").write_text(yaml.safe_dump(sc))
        for i in range(RUNS):
            for start in (("fork", "exec") if i % 2 == 0 else ("exec", "fork")):
                wall = timed([MARSIS, "launch", tmp / f"{start}.yaml", "--out", tmp / f"b{i}", "--quiet"], tmp)
                st = loop_stats(tmp / f"b{i}" / f"two_s_{start}")
                walls[start].append(wall)
                fixed[start].append(wall - st.wall_s)
        for start in fixed:
            f, w = sorted(fixed[start]), sorted(walls[start])
            out[f"launch 2 s wall ({start})"], out[f"launch fixed cost ({start})"] = w[RUNS // 2], f[RUNS // 2]
            out[f"launch fixed cost max ({start})"] = f[-1]
        f, w = sorted(fixed["fork"]), sorted(walls["fork"])
        out["launch 2 s wall"], out["launch fixed cost"] = w[RUNS // 2], f[RUNS // 2]
        print(f"  marsis launch of a 2 s scenario, as a user times it: median {w[RUNS // 2]:.2f} s of {RUNS}, "
              f"of which stepping {w[RUNS // 2] - f[RUNS // 2]:.2f} s; the user's fixed cost median {f[RUNS // 2]:.2f} s, "
              f"max {f[-1]:.2f} s (goal {GOAL_FIXED_S} s: {'met' if f[-1] <= GOAL_FIXED_S else 'NOT met'}); "
              f"with node_start: exec beside it, median {sorted(fixed['exec'])[RUNS // 2]:.2f} s, "
              f"max {sorted(fixed['exec'])[-1]:.2f} s")
    return out


def report() -> float:
    """``marsis report`` from scratch (its four runs, the audit, the figures), as a user times it."""
    with tempfile.TemporaryDirectory() as tmp:
        t = time.perf_counter()
        r = subprocess.run([MARSIS, "report", "--out", tmp, "--quiet"], cwd=tmp, capture_output=True, text=True)
        wall = time.perf_counter() - t
    if r.returncode:
        raise SystemExit(f"marsis report failed: {r.stdout}{r.stderr}")
    parts = next((ln for ln in r.stdout.splitlines() if ln.startswith("report: the four runs")), "")
    print(f"  marsis report from scratch: {wall:.1f} s ({parts.removeprefix('report: ')})")
    return wall


if __name__ == "__main__":
    from benchmarks import use_installed_packages
    use_installed_packages()
    main()
