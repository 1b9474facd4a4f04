"""``make docs``, first half: every page of the documentation site that states a fact the code
or a measurement holds is generated here, into ``docs/generated/`` (ignored by git), so that
it cannot drift from them. The hand-written pages include these (``--8<--`` snippets) and
quote no number a command produces.

* reference: scenario keys (the pre-flight's schema), campaign spec keys, every CLI command and
  option (argparse), every parameter file's keys with their defaults and comments, the topics
  of a real run (who publishes and reads each, its type, its QoS; the message fields from the
  ``.msg`` files), the exit codes;
* runs: what ``make run`` and ``marsis sil`` print, and the figures of ``marsis plot``, from a run
  made now;
* the model: ``marsis audit``, ``marsis modes`` and ``marsis budget`` in their Markdown form;
* benchmarks: the last ``make bench`` (``benchmarks/results/latest.json`` and ``history.csv``);
* the test suite's parts and what each costs (the JUnit file of the last ``make test``).
"""
from __future__ import annotations

import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "docs" / "generated"
PY = sys.executable


def marsis(*args, cwd=None, check=True) -> subprocess.CompletedProcess:
    r = subprocess.run([PY, "-m", "marsis_sim.cli", *map(str, args)], capture_output=True, text=True,
                       cwd=cwd or ROOT, timeout=900)
    if check and r.returncode:
        raise SystemExit(f"gen_docs: marsis {' '.join(map(str, args))} failed:\n{r.stdout}{r.stderr}")
    return r


def write(name: str, text: str) -> None:
    f = OUT / name
    f.parent.mkdir(parents=True, exist_ok=True)
    f.write_text(text if text.endswith("\n") else text + "\n")


def cell(s) -> str:
    """Text for a table cell: pipes escaped, and brackets (the sources' tags [P], [A] would read
    as Markdown reference links)."""
    return str(s).replace("|", "\\|").replace("\n", " ").replace("[", "\\[").replace("]", "\\]")


# ---- reference ---------------------------------------------------------------------------
def scenario_keys() -> None:
    from marsis_sim.scenario.model import SCENARIO_SCHEMA
    rows = [f"| `{k}` | {cell(m)} | {cell(d)} |" for k, (m, d) in SCENARIO_SCHEMA.items()]
    write("scenario_keys.md", "| key | meaning | default |\n|---|---|---|\n" + "\n".join(rows))


def campaign_keys() -> None:
    from marsis_sim.campaign import dists, spec
    L = ["| key | meaning | default |", "|---|---|---|"]
    L += [f"| `campaign.{k}` | {cell(m)} | {cell(d)} |" for k, (m, d) in spec.CAMPAIGN_SCHEMA.items()]
    L += ["", "A dispersion's keys: " + ", ".join(f"`{k}`" for k in spec.DISPERSION_KEYS) + "; the scenario's own keys a "
          "dispersion may set: " + ", ".join(f"`{k}`" for k in spec.SCENARIO_PATHS) + "; `worst:` keys: "
          + ", ".join(f"`{k}`" for k in spec.WORST_KEYS) + ".", "", "| distribution | keys |", "|---|---|"]
    L += [f"| `{k}` | {', '.join(f'`{x}`' for x in v)} |" for k, v in dists.KEYS.items()]
    L += ["", "Samplings: " + ", ".join(f"`{s}`" for s in dists.SAMPLINGS) + "."]
    write("campaign_keys.md", "\n".join(L))


def cli_default(a: argparse.Action) -> str:
    """What an argument is when it is not given, said for every kind of argument."""
    if not a.option_strings:
        return "required" if a.nargs not in ("?", "*") else ("none" if a.default is None else f"`{a.default}`")
    if isinstance(a, (argparse._StoreTrueAction, argparse._StoreFalseAction)):
        return "off" if isinstance(a, argparse._StoreTrueAction) else "on"
    if a.required:
        return "required"
    if a.default is None:
        m = re.search(r"\(default:? ([^)]*)\)", a.help or "")
        return m[1] if m else "none"
    if isinstance(a.default, list):
        return " ".join(f"`{x}`" for x in a.default) or "none"
    return f"`{a.default}`"


def cli_reference() -> None:
    from marsis_sim.cli import build_parser, subcommands
    L = []
    for words, p in subcommands(build_parser()):
        name = "marsis " + " ".join(words)
        L += [f"### `{name}`", "", cell(p.description or ""), "", "```", p.format_usage().strip(), "```", ""]
        opts = [a for a in p._actions if not isinstance(a, argparse._HelpAction)]
        if opts:
            L += ["| argument | meaning | default |", "|---|---|---|"]
            for a in opts:
                flag = ", ".join(a.option_strings) or a.dest
                L.append(f"| `{flag}` | {cell(a.help or '')} | {cli_default(a)} |")
            L.append("")
    write("cli.md", "\n".join(L))


def parameters() -> None:
    """Each parameter file: its header and every key with its value and comment, as written."""
    import yaml
    L = []
    for f in sorted((ROOT / "ros_ws" / "config").glob("*.yaml")):
        text = f.read_text()
        head = []
        for line in text.splitlines():
            if not line.startswith("#"):
                break
            head.append(line[1:].strip())
        L += [f"### `{f.name}`", "", " ".join(head), "", "| parameter | value | note |", "|---|---|---|"]
        node = yaml.compose(text)
        lines = text.splitlines()

        def walk(n, path):
            if isinstance(n, yaml.MappingNode):
                for k, v in n.value:
                    key = k.value
                    p = path + [key]
                    if isinstance(v, yaml.MappingNode):
                        walk(v, p)
                    else:
                        src = lines[k.start_mark.line]
                        m = re.search(r"#\s*(.*)$", src)
                        val = text[v.start_mark.index:v.end_mark.index].replace("\n", " ")
                        val = re.sub(r"\s+", " ", re.sub(r"#[^\n]*", "", val))[:80]
                        shown = [x for x in p if x not in ("ros__parameters",) and not x.startswith("/**")]
                        L.append(f"| `{'.'.join(shown[1:] if len(shown) > 1 and f.name != 'booms.yaml' else shown)}` | "
                                 f"`{val.strip().replace('|', '&#124;')}` | {cell(m[1]) if m else ''} |")
        walk(node, [])
        L.append("")
    write("parameters.md", "\n".join(L))


def messages() -> str:
    L = []
    for f in sorted((ROOT / "src" / "marsis_msgs" / "msg").glob("*.msg")):
        L += [f"#### `marsis_msgs/msg/{f.stem}`", "", "```", f.read_text().strip(), "```", ""]
    return "\n".join(L)


def topics(bags: Path) -> None:
    """The topics of a real run with faults (every node of the system): from the graph the
    recorder saw and from the bag."""
    from marsis_sim.bag.dataset import open_bag
    d = bags / "faulty"
    graph = json.loads((d / "launch" / "graph.json").read_text())
    bag = open_bag(d)
    steps = len(bag["/marsis/truth/attitude"]) if "/marsis/truth/attitude" in bag else 1
    L = ["| topic | type | published by | read by | QoS offered | messages per step |", "|---|---|---|---|---|---|"]
    for t, g in sorted(graph.items()):
        if t in ("/rosout", "/parameter_events"):
            continue
        q = next(iter(g["publishers"].values()), {})
        qos = f"{q.get('reliability', '')}, {q.get('durability', '')}"   # (DDS does not tell a reader the history)
        n = len(bag[t]) / steps if t in bag else 0
        L.append(f"| `{t}` | `{g['type']}` | {', '.join(sorted(g['publishers']))} | "
                 f"{', '.join(sorted(x for x in g['subscribers'] if x != 'recorder')) or '-'} (and the recorder) | "
                 f"{qos} | {n:.2g} |")
    L += ["", "Every node also publishes `/rosout` and `/parameter_events`, which the recorder records too.", "",
          "### Message definitions", "", messages()]
    write("topics.md", "\n".join(L))


def exit_codes() -> None:
    from marsis_sim.cli.exit_codes import markdown
    write("exit_codes.md", markdown())


# ---- runs ---------------------------------------------------------------------------------
def runs(tmp: Path) -> Path:
    """``make run``'s output and figures, ``marsis sil``'s verdict, and a run with faults (the
    topics' reference), all made now."""
    import yaml
    bags = tmp / "bags"
    r = marsis("launch", "paper_closed_loop_flex_2pct", "--out", bags, cwd=tmp)
    write("make_run.txt", re.sub(r"pid \d+", "pid N", r.stdout.replace(str(tmp), "/home/user/marsis")))
    a = marsis("analyze", bags / "paper_closed_loop_flex_2pct", cwd=tmp)
    write("analyze.txt", a.stdout.replace(str(tmp), "/home/user/marsis"))
    marsis("launch", "paper_open_loop_flex_2pct", "--out", bags, "--quiet", cwd=tmp)
    marsis("plot", bags / "paper_open_loop_flex_2pct", bags / "paper_closed_loop_flex_2pct", "--out",
           OUT / "figures", cwd=tmp)
    import shutil
    (ROOT / "docs" / "figures").mkdir(exist_ok=True)       # the README's figure (tracked: GitHub shows it)
    shutil.copy(OUT / "figures" / "fig_pitch.png", ROOT / "docs" / "figures" / "pitch_open_and_closed_loop.png")
    marsis("animate", bags / "paper_closed_loop_flex_2pct", "--out", OUT / "figures" / "closed_loop.gif", cwd=tmp)
    s = marsis("sil", "--controller", f"{PY} {ROOT / 'examples' / 'pd_controller' / 'pd_controller.py'}",
               "--out", tmp / "sil", "--quiet", cwd=tmp, check=False)
    write("sil_verdict.txt", s.stdout.replace(str(tmp), "/home/user/marsis"))
    sc = yaml.safe_load((ROOT / "ros_ws" / "scenarios" / "paper_closed_loop_flex_2pct.yaml").read_text())
    sc.update(name="faulty", duration_s=20.0, params_dir=str(ROOT / "ros_ws" / "config"),
              faults={"seed": 1, "command_delay_steps": 1, "sensor": {"attitude_noise_rad": 1e-6}})
    (tmp / "faulty.yaml").write_text(yaml.safe_dump(sc))
    marsis("launch", tmp / "faulty.yaml", "--out", bags, "--quiet", cwd=tmp)
    return bags


def model() -> None:
    marsis("audit", "--markdown", OUT / "audit.md")
    marsis("modes", "--markdown", OUT / "modes.md", "--plot", OUT / "figures" / "modes", "--mode", "10", "--mode", "13")
    marsis("budget", "--markdown", OUT / "budget.md")
    doublet = marsis("campaign", "booms", "flown_closed_loop").stdout
    orbit = marsis("campaign", "booms", "flown_nadir_orbit").stdout
    write("booms_share.md", "## Through the paper's doublet\n\n" + doublet + "\n## Over an orbit of nadir hold\n\n"
          + orbit)


# ---- measurements -------------------------------------------------------------------------
def benchmarks() -> None:
    f = ROOT / "benchmarks" / "results" / "latest.json"
    if not f.is_file():
        write("benchmarks.md", "No `make bench` has been run in this tree (`benchmarks/results/latest.json`).")
        return
    b = json.loads(f.read_text())
    m = b["machine"]
    pp = b["pingpong_round_trips_s"]
    L = [f"Measured by `make bench` on {m['date']} at commit `{m['commit'][:12]}`"
         f"{' (with uncommitted changes)' if m.get('dirty') else ''}, {m['cores']} cores, Python {m['python']}. "
         f"Every figure of one run, side by side: the machine's bare two-process rclpy ping-pong read "
         f"**{pp:.0f} round trips/s** in it (a shared machine's speed moves; compare the lines with each other).", "",
         "## The ROS lock-step loop", "",
         "| loop | vehicle | layout | steps/s | x real time | of the ping-pong rate | fixed start + shutdown [s] |",
         "|---|---|---|---|---|---|---|"]
    for x in b["loops"]:
        L.append(f"| {x['hz']} Hz | {x['vehicle']} | {x['layout']} | {x['steps_s']:.0f} | {x['x_real_time']:.1f} | "
                 f"{x['of_pingpong']:.2f} | {x['fixed_s']:.2f} |")
    fv = b.get("flown_vs_ideal") or {}
    for layout in ("processes", "composed"):
        if layout in fv:
            f = fv[layout]
            cpu = f.get("cpu_ms_per_step") or {}
            L += ["", f"With the sensors Mars Express flew (the sensors node, the on-board MEKF), {layout}: "
                      f"{f['flown_steps_s']:.0f} steps/s against {f['ideal_steps_s']:.0f} on the ideal sensors, "
                      f"**{f['ratio']:.2f}** of their speed (goal 0.8)"
                      + ("; CPU per step, " + "; ".join(f"{k}: " + ", ".join(f"{n} {v:.2f} ms" for n, v in sorted(x.items()))
                                                       for k, x in cpu.items()) if cpu else "") + "."]
    fc = b["fixed_cost_s"]
    L += ["", f"The paper scenario's fixed cost (launch to the first step, and the last step to exit), 5 runs: "
              f"min {fc[0]:.2f} s, median {fc[2]:.2f} s, max {fc[-1]:.2f} s (goal: 1.5 s in every run).", "",
          "## In process (no ROS)", "", "| run | x real time |", "|---|---|"]
    L += [f"| 100 s, 10 Hz, {k} | {v:.0f} |" for k, v in b["vehicle"]["in_process_x_real_time"].items()]
    if "batch64_x_real_time_per_case" in b["vehicle"]:
        L += [f"| 100 s, 10 Hz, closed flexible (C step), 64 cases of one vehicle together, per case | "
              f"{b['vehicle']['batch64_x_real_time_per_case']:.0f} |", "",
              "The goal for one case, closed loop, C step: 2000 times real time"
              + (f" (the machine's reference loop, a fixed pure-Python loop, took {b['vehicle']['reference_s']:.3f} s "
                 f"then: a shared machine's speed swings by half within minutes)" if "reference_s" in b["vehicle"] else "")
              + ". The plant's step with its outputs "
              "(what the loop asks of the plant per control period), per case and step (goal 30 us for one case): "
              + ", ".join(f"{k} {v:.1f} us" for k, v in b["vehicle"]["plant_step_us"].items()) + "."]
    L += ["", f"One vehicle eigen-solution (boom modes, hybrid model, every mode labelled): "
              f"{b['vehicle']['eigen_solution_s']:.3f} s. Library costs: " +
          ", ".join(f"{k} {v:.1f}" for k, v in b["library_us"].items()) + ".", "",
          "## The integrator's step", "", "The paper's closed loop, max difference to 32 steps per period:", "",
          "| steps per 0.1 s | h [s] | pitch [rad] | wheel [N m s] | dipole tip [m] |", "|---|---|---|---|---|"]
    c = b["convergence"]
    L += [f"| {x['steps_per_period']} | {x['h_s']:.4f} | {x['pitch_rad']:.2e} | {x['wheel_nms']:.2e} | {x['tip_m']:.2e} |"
          for x in c["closed_loop"]]
    L += ["", f"(peaks: pitch {c['peaks']['pitch_rad']:.3e} rad, wheel {c['peaks']['wheel_nms']:.3f} N m s, tip "
              f"{c['peaks']['tip_m']:.3e} m.) A torque-free tumble with vibrating booms, 100 s, no damping, relative "
              f"drift:", "", "| h [s] | momentum | energy |", "|---|---|---|"]
    L += [f"| {x['h_s']:.3f} | {x['momentum']:.1e} | {x['energy']:.1e} |" for x in c["tumble"]]
    L += ["", f"The highest boom mode kept is {c['highest_mode_hz']:.1f} Hz.", "", "## Boom eigen-solutions", "",
          f"Default mesh, modes and participation: {b['structure']['default_mesh_ms']:.1f} ms.", "",
          "| elements | dofs | SVD dense [ms] | direct dense [ms] | direct sparse [ms] | f1 [Hz] |",
          "|---|---|---|---|---|---|"]
    L += [f"| {x['elements']} | {x['dofs']} | {x['svd_dense_ms']:.1f} | {x['direct_dense_ms']:.1f} | "
          f"{x['direct_sparse_ms']:.1f} | {x['f1_hz']:.7f} |" for x in b["structure"]["meshes"]]
    g, s, cl = b["bags"], b["sil"], b["cli"]
    L += ["", "## Bags, SIL, command line", "",
          f"- A 100 s, 100 Hz bag ({g['load_messages']} messages) loads into numpy columns in {g['load_api_s']:.2f} s, "
          f"{g['load_ratio']:.2f} times a raw MCAP read (goals: 2 s, 3 times).",
          f"- Playback at rate 1: timing error median {g['playback_median_ms']:.2f} ms, p99 {g['playback_p99_ms']:.2f} ms, "
          f"max {g['playback_max_ms']:.2f} ms (bound: p99 under 5 ms).",
          f"- `marsis sil` {s['sil_s']:.2f} s beside a plain launch {s['plain_s']:.2f} s: {s['ratio']:.2f} times (goal 1.2).",
          f"- `marsis --help` {cl['marsis --help']:.2f} s, `marsis check` {cl['marsis check']:.2f} s (medians; goal "
          f"under 0.3 s). A whole `marsis launch` of a 2 s scenario, as a user times it: {cl['launch 2 s wall']:.2f} s, "
          f"a fixed cost (less the stepping) of median **{cl['launch fixed cost']:.2f} s**, max "
          f"{cl['launch fixed cost max (fork)']:.2f} s (goal 1.5 s); with `node_start: exec` (an interpreter per node) "
          f"beside it: median {cl['launch fixed cost (exec)']:.2f} s, max {cl['launch fixed cost max (exec)']:.2f} s.",
          f"- `marsis report` from scratch: {b['report_s']:.1f} s.", ""]
    sc = b.get("scene")
    if sc:
        a = sc["animation"]
        again = sc.get("measured")
        L += ["## The scene and animations", "",
              *([f"(Measured by `python -m benchmarks.scene` on {again['date']} at commit `{again['commit'][:12]}`, "
                 f"after the run above.)", ""] if again else []),
              f"- The loop with the scene node against without it (the paper's closed loop, 10 Hz, 200 s, "
              f"{sc['pairs']} interleaved pairs): median speed ratio **{sc['median_ratio']:.3f}** (pairs "
              f"{min(sc['ratios']):.2f} to {max(sc['ratios']):.2f}; goal {sc['goal']}: "
              f"{'met' if sc['met'] else 'NOT met'}).",
              *([f"- What it costs in CPU (each node's, median of the runs): the scene node {statistics.median(sc['scene_cpu_s']):.2f} s, "
                 f"{100 * sc['scene_cpu_share']:.1f} % of a run's, its start included; what the other nodes spend more "
                 f"with it (the plant's samples, the recorder's three more messages a frame) {sc['others_extra_cpu_s']:+.2f} s, "
                 f"beside their {statistics.median(sc['cpu_off_s']):.2f} s without it."] if "scene_cpu_s" in sc else []),
              f"- `marsis animate` of the paper's closed loop (100 s at 10x, 101 frames): {a['animate_100s_s']:.1f} s "
              f"(goal under {a['goal_s']:g} s).", ""]
    cp = b["campaigns"]
    p = cp["paper_1109"]
    L += ["## Campaigns", "",
          f"- The paper's closed loop, {p['cases']} dispersed cases of 130 s, default engine: **{p['wall_s']:.1f} s** "
          + (f"(the median of {len(p['walls_s'])} runs: {', '.join(f'{w:.1f}' for w in p['walls_s'])} s) "
             if "walls_s" in p else "")
          + f"(goal 30 s); per case (median) preparation {p['prep_s']:.0f} ms, stepping {p['step_s']:.0f} ms, "
          f"analysis {p['analysis_s']:.0f} ms"
          + (f" (the machine's reference loop {p['reference_s'][0]:.3f} s before it, {p['reference_s'][1]:.3f} s after)"
             if "reference_s" in p else "") + "."]
    if "limit" in p:
        lim, pw = p["limit"], p["limit"]["parts_wall_s"]
        L += [f"- Its limit on this machine, the compiled plant step's cost ({lim['step_us']:.1f} us per case and step, "
              f"a batch of 64 dispersed vehicles) times {p['steps']:.0f} steps times {p['cases']} cases over "
              f"{m['cores']} cores: **{lim['limit_s']:.1f} s**. The wall's parts (each part's CPU over the cores): "
              f"preparation {pw['prep_s']:.1f} s, stepping {pw['step_s']:.1f} s ({pw['step_s'] / lim['limit_s']:.1f} "
              f"times the limit: the flight software's law and the sensor faults beside the plant), analysis "
              f"{pw['analysis_s']:.1f} s, the rest (the workers' start, storage, an idle core at the end) "
              f"{p['wall_s'] - sum(pw.values()):.1f} s."]
        a = lim.get("per_case_ms")
        if a:
            L += [f"- Per case (a batch of 64 in one process, as a worker runs it): preparation {a['preparation']:.1f} ms, "
                  f"of which the two boom eigen-solutions {a['boom eigen-solutions']:.1f} ms (each case draws its own "
                  f"root springs: none can be shared), the integrator's stage matrices {a['stage matrices']:.1f} ms and "
                  f"the scenario's check {a['scenario check']:.1f} ms; stepping {a['stepping']:.1f} ms; analysis "
                  f"{a['analysis']:.1f} ms, of which the oscillation fits {a['oscillation fits']:.1f} ms. The "
                  f"eigen-solutions, the stage matrices, the fits and the compiled step alone come to "
                  f"**{lim['numerics_floor_s']:.1f} s** over the cases and cores: the floor of these numerics, before "
                  f"any other cost."]
    L += ["", "What each kind of dispersion costs a case (median, CPU):", "",
          "| dispersions of | preparation [ms] | stepping [ms] | analysis [ms] |", "|---|---|---|---|"]
    L += [f"| {k} | {v['prep_s']:.1f} | {v['step_s']:.1f} | {v['analysis_s']:.1f} |" for k, v in cp["kinds"].items()]
    sh, e = cp["shared"], cp["engines"]
    L += ["", f"- Batches that share the plant ({sh['cases']} cases): stepping alone **{sh['stepping_x']:,.0f} times real "
              f"time** in aggregate (goal 10^4), {sh['end_to_end_x']:,.0f} end to end (with preparation and analysis).",
          f"- Dask LocalCluster {e['dask_s']:.1f} s against local {e['local_s']:.1f} s on the 1109 cases"
          f"{' (each the mean of two runs, interleaved)' if 'dask_runs_s' in e else ''}: "
          f"{100 * (e['ratio'] - 1):+.0f} % (goal within 10 %).",
          "- The ROS tier: " + ", ".join(f"{v:.1f} cases of 130 s per minute with {k} at once" for k, v in cp["ros"].items())
          + "."]
    if cp.get("flown"):
        fl = cp["flown"]
        L += [f"- The flown sensors in process (`flown_closed_loop`, {fl['cases']} cases of 100 s, each case its "
              f"sensors and its on-board MEKF): {fl['wall_s']:.1f} s, **{fl['cases_per_s']:.1f} cases/s**; per case "
              f"(median) preparation {fl['prep_s']:.0f} ms, stepping {fl['step_s']:.0f} ms, analysis "
              f"{fl['analysis_s']:.0f} ms."]
    if cp.get("worst"):
        def frac(v, key):
            return "-" if v.get(key) is None else f"{v[key]:.4f}"
        per = next((v.get("step_s") for v in cp["worst"].values() if v.get("step_s")), None)
        L += ["", "The worst-case searches over the paper's disturbance limits (|tau| <= 0.33 N m over the doublet's "
              "12 s; the search over 12 intervals of 1 s), each as a fraction of the limit: the linear program "
              + (f"with one level per {per:g} s control period (the wheels can change torque every period)" if per
                 else "over the 12 intervals (measured before the limit was solved at the control period)") + ":", "",
              "| metric | limit | the paper's doublet | the search | the 12-level program | the limit's profile, nonlinear plant | cases |",
              "|---|---|---|---|---|---|---|"]
        L += [f"| {k} | {v['limit']:.5g} | {frac(v, 'doublet_fraction')} | {frac(v, 'search_fraction')} | "
              f"{frac(v, 'levels_fraction')} | {frac(v, 'limit_profile_fraction')} | {v['cases']} |"
              for k, v in cp["worst"].items()]
    hist = ROOT / "benchmarks" / "results" / "history.csv"
    if hist.is_file():
        rows = [r.split(",") for r in hist.read_text().strip().splitlines()]
        L += ["", "## History", "", "| " + " | ".join(rows[0]) + " |", "|" + "---|" * len(rows[0])]
        L += ["| " + " | ".join(r) + " |" for r in rows[1:]]
    write("benchmarks.md", "\n".join(L))


def campaign_findings() -> None:
    """What the shipped paper campaign finds, from the last measurement of it (make bench, or
    python -m benchmarks.campaign --paper): the sentences the campaigns tutorial quotes."""
    f = ROOT / "benchmarks" / "results" / "latest.json"
    p = (json.loads(f.read_text()).get("campaigns", {}) if f.is_file() else {}).get("paper_1109", {})
    fi = p.get("findings")
    if not fi:
        write("campaign_findings.md", "The shipped campaign has not been measured in this tree "
              "(`python -m benchmarks.campaign --paper` runs it).")
        return
    at = p.get("findings_commit") or json.loads(f.read_text())["machine"]["commit"]
    reqs = fi["requirements"]
    every = next(r for r in reqs if r["requirement"] == "*")
    L = [f"The shipped `paper_closed_loop` campaign ({fi['cases']} cases; measured at commit `{at[:12]}`): "
         f"**{every['passed']} of {every['cases']}** cases meet every requirement, the pass rate's exact 95 % "
         f"interval is {100 * every['ci95'][0]:.2f} to {100 * every['ci95'][1]:.2f} %, and the reliability "
         f"demonstrated at 95 % confidence is **{100 * every['demonstrated_95']:.2f} %**"
         + (" (every case passed: the success-run figure)." if every["passed"] == every["cases"] else
            " (some cases fail: a campaign that finds them is doing its job; the report's worst cases say which)."),
         "", "| requirement | passed | of | demonstrated at 95 % | worst case (measured) |", "|---|---|---|---|---|"]
    for r in reqs:
        if r["requirement"] == "*":
            continue
        w = "" if r["worst_measured"] is None else f"case {r['worst_case']}: {r['worst_measured']:.4g}"
        L.append(f"| {r['requirement']} | {r['passed']} | {r['cases']} | {100 * r['demonstrated_95']:.2f} % | {w} |")
    write("campaign_findings.md", "\n".join(L))


def fdir_findings() -> None:
    """What the shipped FDIR campaigns find, from the last measurement of them (make bench, or
    python -m benchmarks.fdir): the detection probability per failure kind, the detection times
    and the false-alarm bound, as the flight software page quotes them."""
    f = ROOT / "benchmarks" / "results" / "latest.json"
    fd = (json.loads(f.read_text()) if f.is_file() else {}).get("fdir")
    if not fd:
        write("fdir_findings.md", "The FDIR campaigns have not been measured in this tree "
              "(`python -m benchmarks.fdir` runs them).")
        return
    from marsis_sim.campaign.fdir_report import markdown_lines
    L = [f"Measured at commit `{fd['commit'][:12]}` (`python -m benchmarks.fdir`)."]
    for name in ("fdir_wheel_failures", "fdir_false_alarms", "safe_mode_acquisition"):
        c = fd.get(name) or {}
        every = next((r for r in (c.get("findings") or {}).get("requirements", []) if r["requirement"] == "*"), None)
        L += ["", f"### `{name}`: {every['cases'] if every else '?'} cases in {c.get('wall_s', 0):.0f} s", ""]
        if every:
            L += ["| requirement | passed | of | demonstrated at 95 % | worst case (measured) |", "|---|---|---|---|---|"]
            for r in c["findings"]["requirements"]:
                name_r = "every requirement" if r["requirement"] == "*" else r["requirement"]
                w = "" if r["worst_measured"] is None else f"case {r['worst_case']}: {r['worst_measured']:.4g}"
                L.append(f"| {name_r} | {r['passed']} | {r['cases']} | {100 * r['demonstrated_95']:.2f} % | {w} |")
        L += [x for x in markdown_lines({"fdir": c.get("fdir"), "safe_mode": c.get("safe_mode")})
              if not x.startswith("## ") and not (x.startswith("Detection: the cases") and x in L)]
    write("fdir_findings.md", "\n".join(L))


def tests() -> None:
    """Per test file: tests and time, from the last ``make test`` (its JUnit file)."""
    import xml.etree.ElementTree as ET
    f = ROOT / ".test-results.xml"
    if not f.is_file():
        write("tests.md", "No `make test` has run in this tree yet (`.test-results.xml`).")
        return
    by: dict[str, list] = {}
    for tc in ET.parse(f).getroot().iter("testcase"):
        mod = tc.get("classname", "").split(".")[0] or tc.get("file", "")
        by.setdefault(mod, []).append(float(tc.get("time", 0.0)))
    total = sum(sum(v) for v in by.values())
    L = [f"The last `make test` in this tree: {sum(len(v) for v in by.values())} tests, {total:.0f} s of test time.", "",
         "| part | tests | time [s] |", "|---|---|---|"]
    L += [f"| `{k}` | {len(v)} | {sum(v):.1f} |" for k, v in sorted(by.items(), key=lambda kv: -sum(kv[1]))]
    write("tests.md", "\n".join(L))


def main() -> None:
    os.environ.setdefault("MARSIS_ROOT", str(ROOT))
    OUT.mkdir(parents=True, exist_ok=True)
    scenario_keys()
    campaign_keys()
    cli_reference()
    parameters()
    exit_codes()
    with tempfile.TemporaryDirectory() as t, ThreadPoolExecutor(1) as pool:
        tmp = Path(t)
        modelled = pool.submit(model)       # independent of the runs: beside them, on the other core
        bags = runs(tmp)
        topics(bags)
        modelled.result()
    benchmarks()
    campaign_findings()
    fdir_findings()
    tests()
    print(f"gen_docs: wrote {len(list(OUT.rglob('*')))} files into {OUT}")


if __name__ == "__main__":
    main()
