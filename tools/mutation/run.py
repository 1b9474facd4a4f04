"""``make mutate``: mutation testing of the physics, the flight software and the recorder.

1. Curated domain mutations (``domain_mutations.yaml``): each applied alone to a copy of the
   tree, the fast suite (or, for node and recorder code, the selected integration tests) run
   against it; every one must be killed. The killing test is printed beside what it checks.
2. Generic mutations by mutmut (pinned) of the loop's physics (frames, orbit, spacecraft,
   plant model, disturbance, simulate, the flexible dynamics) and the flight software (attitude,
   control law, allocation) against the fast tests, in a flattened copy of the tree (mutmut
   names modules from paths under ``src/``); the score per module and the survivors are
   printed. (The boom and vehicle model builders are held by the curated list and by the
   analytic and cross-model tests; their generic run takes hours on two cores.)

Usage: ``python tools/mutation/run.py [--curated-only | --generic-only | --check] [--only ID ...]
[--sample N | --mutants NAME ...]``.
Exit status 1 when a curated mutation survives or a generic survivor is not explained in
``survivors.yaml`` (each entry: the mutant, its mutated line, equivalent or not observable, why).
"""
from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[2]
HERE = Path(__file__).resolve().parent
COPY = ("src", "tests", "examples", "VERSION", "pytest.ini", "ros_ws/config", "ros_ws/scenarios", "ros_ws/requirements",
        "ros_ws/campaigns", "README.md", "CHANGELOG.md", "docs", "tools", "mkdocs.yml", "Makefile", ".ci", "benchmarks")
#: tests that fail on every mutated copy whatever the mutation, so that their failure says nothing
#: of the physics: the check that each curated mutation applies (its text changed), and the
#: fork-against-exec comparison (a forked node imports the installed packages, an exec'd one
#: the copy's: any change to the copy makes them differ)
NOT_A_KILL = ["--ignore=tests/test_mutation_list.py", "--ignore=tests/test_forkserver.py"]
FAST = ["-m", "not integration", *NOT_A_KILL]


def _copy_tree(dst: Path) -> None:
    for rel in COPY:
        s, d = ROOT / rel, dst / rel
        d.parent.mkdir(parents=True, exist_ok=True)
        if s.is_dir():
            shutil.copytree(s, d, ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
        else:
            shutil.copy2(s, d)


def mutation_problems(path: Path = HERE / "domain_mutations.yaml", root: Path = ROOT) -> list[str]:
    """Every curated mutation that no longer applies, one line each: its file gone, or its
    ``find`` not exactly once in it (the code it mutates moved); ids given twice."""
    muts = yaml.safe_load(path.read_text())["mutations"]
    out, seen = [], set()
    for m in muts:
        if m["id"] in seen:
            out.append(f"mutation {m['id']}: the id is given twice")
        seen.add(m["id"])
        f = root / m["file"]
        if not f.is_file():
            out.append(f"mutation {m['id']}: no file {m['file']}")
            continue
        n = f.read_text().count(m["find"])
        if n != 1:
            out.append(f"mutation {m['id']}: 'find' occurs {n} times in {m['file']} (must be exactly once)")
        elif m["find"] == m["replace"]:
            out.append(f"mutation {m['id']}: 'replace' is 'find'")
    return out


def load_mutations(path: Path = HERE / "domain_mutations.yaml") -> list[dict]:
    """The curated list, every mutation checked to apply (all problems said at once)."""
    bad = mutation_problems(path)
    if bad:
        raise SystemExit(f"{path.name}: {len(bad)} curated mutations do not apply:\n  " + "\n  ".join(bad))
    return yaml.safe_load(path.read_text())["mutations"]


def _pytest(tree: Path, args: list[str], timeout: float) -> tuple[int, str]:
    env = dict(os.environ, MARSIS_CACHE="0", MARSIS_ROOT=str(tree),
               PYTHONPATH=os.pathsep.join([str(tree / "src" / "marsis_sim"), str(tree / "src" / "marsis_adcs"),
                                           os.environ.get("PYTHONPATH", "")]),
               PYTHONDONTWRITEBYTECODE="1")
    try:
        r = subprocess.run([sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider", *args],
                           cwd=tree, env=env, capture_output=True, text=True, timeout=timeout)
        return r.returncode, r.stdout + r.stderr
    except subprocess.TimeoutExpired:
        return -1, "timeout"


def _test_args(m: dict) -> list[str]:
    if m.get("tests", "fast") == "integration":
        return ["-m", "integration", "-k", m["select"], *NOT_A_KILL]
    return FAST


def run_curated(only: list[str] | None = None) -> bool:
    muts = [m for m in load_mutations() if not only or m["id"] in only]
    print(f"Curated domain mutations: {len(muts)}")
    with tempfile.TemporaryDirectory(prefix="marsis_mutate_") as tmp:
        tree = Path(tmp) / "tree"
        _copy_tree(tree)
        for kind in sorted({m.get("tests", "fast") for m in muts}):     # the baseline must pass
            args = FAST if kind == "fast" else ["-m", "integration", "-k",
                                                " or ".join(f"({m['select']})" for m in muts
                                                            if m.get("tests") == "integration")]
            rc, out = _pytest(tree, args, 1800)
            if rc != 0:
                print(out[-3000:])
                raise SystemExit(f"baseline ({kind} tests) fails on the unmutated tree: fix that first")
        survivors = []
        for m in muts:
            f = tree / m["file"]
            original = f.read_text()
            f.write_text(original.replace(m["find"], m["replace"]))
            t0 = time.monotonic()
            rc, out = _pytest(tree, _test_args(m), 900)
            f.write_text(original)
            killer = re.search(r"^FAILED (\S+)", out, re.M) or re.search(r"^ERROR (\S+)", out, re.M)
            if rc == 0:
                survivors.append(m)
                verdict, by = "SURVIVED", "-"
            elif rc == -1:
                verdict, by = "killed (timeout)", "-"
            else:
                verdict, by = "killed", killer.group(1).split("::")[-1] if killer else f"pytest exit {rc}"
            print(f"  {m['id']:<36} {verdict:<9} {time.monotonic() - t0:5.1f} s  by {by}\n"
                  f"  {'':<36} checks: {m['checks']}", flush=True)
    print(f"Curated: {len(muts) - len(survivors)}/{len(muts)} killed"
          + (f"; SURVIVED: {', '.join(m['id'] for m in survivors)}" if survivors else ""))
    return not survivors


# ---- generic mutations (mutmut) ------------------------------------------------------------
MUTMUT_CFG = """[mutmut]
source_paths=
    src/marsis_sim/physics/
    src/marsis_adcs/
only_mutate=
    src/marsis_sim/physics/frames.py
    src/marsis_sim/physics/orbit.py
    src/marsis_sim/physics/spacecraft.py
    src/marsis_sim/physics/plant_model.py
    src/marsis_sim/physics/disturbance.py
    src/marsis_sim/simulate.py
    src/marsis_sim/physics/vehicle/dynamics.py
    src/marsis_adcs/attitude.py
    src/marsis_adcs/control_law.py
    src/marsis_adcs/allocation.py
also_copy=
    src/
    ros_ws/
    pytest.ini
pytest_add_cli_args_test_selection=
    -m
    not integration
"""


def _flat_tree(dst: Path) -> None:
    """src/<pkg>/<pkg> -> src/<pkg>: the module paths mutmut derives from file names."""
    _copy_tree(dst)
    for pkg in ("marsis_sim", "marsis_adcs"):
        inner = dst / "src" / pkg / pkg
        tmp = dst / "src" / f"_{pkg}"
        inner.rename(tmp)
        shutil.rmtree(dst / "src" / pkg)
        tmp.rename(dst / "src" / pkg)
    for p in (dst / "src").iterdir():
        if p.name not in ("marsis_sim", "marsis_adcs"):
            shutil.rmtree(p) if p.is_dir() else p.unlink()
    (dst / "setup.cfg").write_text(MUTMUT_CFG)


def run_generic(max_children: int, sample: int, only: list[str] | None = None) -> int:
    """Generate every mutant, then run ``sample`` of them chosen evenly over the sorted names
    (every module in proportion; deterministic), or all with ``sample`` 0. All of them take
    about 1.5 s each on two cores (3400 mutants: 1.5 h), hence the sample. Returns the
    number of survivors that ``survivors.yaml`` does not explain."""
    mutmut = Path(sys.executable).with_name("mutmut")
    with tempfile.TemporaryDirectory(prefix="marsis_mutmut_") as tmp:
        tree = Path(tmp) / "tree"
        _flat_tree(tree)
        env = dict(os.environ, MARSIS_CACHE="0", MARSIS_ROOT=str(tree / "mutants"), PYTHONDONTWRITEBYTECODE="1")
        env.pop("PYTHONPATH", None)

        def mm(*args, check=True):
            r = subprocess.run([str(mutmut), *args], cwd=tree, env=env, capture_output=True, text=True)
            if check and r.returncode != 0:
                print(r.stdout[-2000:], r.stderr[-2000:])
                raise SystemExit(f"mutmut {args[0]} failed")
            return r.stdout
        t0 = time.monotonic()
        # generation and the per-test coverage stats, by running one mutant (mutmut has no
        # generate-only command)
        mm("run", "--max-children", str(max_children), "marsis_adcs.attitude.x_quat_inverse__mutmut_1")
        names = sorted(re.findall(r"^\s*(\S+__mutmut_\d+):", mm("results", "--all", "true"), re.M))
        chosen = names if not sample or sample >= len(names) else \
            [names[int(i * len(names) / sample)] for i in range(sample)]
        if only:                                     # named mutants (a survivor list, say)
            unknown = sorted(set(only) - set(names))
            if unknown:
                raise SystemExit(f"no such mutant: {', '.join(unknown)}")
            chosen = list(only)
        mm("run", "--max-children", str(max_children), *chosen)
        res = mm("results", "--all", "true")
        keep = set(chosen)
        res = "\n".join(line for line in res.splitlines() if line.strip().split(":")[0] in keep)
        print(f"Generic mutations (mutmut): {len(chosen)} of {len(names)} mutants run "
              f"({time.monotonic() - t0:.0f} s):")
        return report_generic(res, lambda name: mm("show", name, check=False), load_explanations())


def load_explanations(path: Path = HERE / "survivors.yaml") -> list[dict]:
    """Generic survivors looked at one by one: each entry names the mutant and the mutated line
    (both must match, so an edit of the function makes its survivors unexplained again) and
    says why no test can or should kill it."""
    entries = yaml.safe_load(path.read_text())["survivors"] if path.is_file() else []
    for e in entries:
        missing = {"mutant", "line", "kind", "why"} - set(e)
        if missing:
            raise SystemExit(f"{path.name}: entry {e.get('mutant', '?')}: missing {sorted(missing)}")
        if e["kind"] not in ("equivalent", "not observable"):
            raise SystemExit(f"{path.name}: entry {e['mutant']}: kind {e['kind']!r}: allowed "
                             "'equivalent', 'not observable'")
    return entries


def _mutated_lines(diff: str) -> list[str]:
    return [d[1:].strip() for d in diff.splitlines() if d.startswith("+") and not d.startswith("+++")]


def report_generic(results: str, show=None, explanations: list[dict] | None = None) -> int:
    """Score per module from ``mutmut results --all true`` lines ``name: status``; each
    survivor is printed with its diff and its explanation. Returns the unexplained count."""
    per = defaultdict(lambda: defaultdict(int))
    survivors = []
    for line in results.splitlines():
        m = re.match(r"\s*([\w.ǁ]+)__mutmut_\d+: (\w[\w ]*)", line)
        if not m:
            continue
        name, status = m.group(1), m.group(2).strip()
        module = re.split(r"\.xǁ|\.x_", name)[0]
        per[module][status] += 1
        if status == "survived":
            survivors.append(line.strip().split(":")[0])
    print(f"  {'module':<44} {'killed':>7} {'survived':>8} {'other':>6} {'score':>7}")
    tk = ts = 0
    for mod in sorted(per):
        c = per[mod]
        k, s = c.get("killed", 0) + c.get("timeout", 0), c.get("survived", 0)
        other = sum(c.values()) - k - s
        tk, ts = tk + k, ts + s
        print(f"  {mod:<44} {k:>7} {s:>8} {other:>6} {100 * k / max(k + s, 1):6.1f}%")
    print(f"  {'all':<44} {tk:>7} {ts:>8} {'':>6} {100 * tk / max(tk + ts, 1):6.1f}%")
    by_name = {e["mutant"]: e for e in explanations or []}
    unexplained = 0
    print(f"  survivors ({len(survivors)}):")
    for name in survivors:
        diff = show(name) if show is not None else ""
        added = _mutated_lines(diff)
        e = by_name.get(name)
        if e is not None and e["line"].strip() in added:
            print(f"    {name}: {e['kind']}: {e['why']}")
        else:
            unexplained += 1
            print(f"    {name}: UNEXPLAINED")
        for d in [d for d in diff.splitlines() if d[:1] in "+-" and not d.startswith(("+++", "---"))][:4]:
            print(f"        {d.strip()[:110]}")
    print(f"  survivors explained: {len(survivors) - unexplained}/{len(survivors)}"
          + (f"; UNEXPLAINED: {unexplained} (add a test or an entry in survivors.yaml)" if unexplained else ""))
    return unexplained


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    g = ap.add_mutually_exclusive_group()
    g.add_argument("--curated-only", action="store_true")
    g.add_argument("--generic-only", action="store_true")
    g.add_argument("--check", action="store_true", help="only check that every curated mutation applies (seconds)")
    ap.add_argument("--only", nargs="+", help="curated mutation ids to run")
    ap.add_argument("--max-children", type=int, default=os.cpu_count() or 2)
    ap.add_argument("--sample", type=int, default=300,
                    help="generic mutants to run, evenly over the sorted names (0: all)")
    ap.add_argument("--mutants", nargs="+", help="generic mutants to run by name (instead of the sample)")
    a = ap.parse_args()
    if a.check:
        n = len(load_mutations())
        print(f"all {n} curated mutations apply")
        raise SystemExit(0)
    ok = True
    if not a.generic_only:
        ok = run_curated(a.only)
    if not a.curated_only and not a.only:
        ok = run_generic(a.max_children, a.sample, a.mutants) == 0 and ok
    raise SystemExit(0 if ok else 1)


if __name__ == "__main__":
    main()
