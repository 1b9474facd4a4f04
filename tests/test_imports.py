"""The house: every import of the project's modules (at the top and inside functions), read
from the source, goes one way. No circles among the modules of src/ and benchmarks/; the
truth model (physics/) imports nothing outside physics/ but the parameter layer and the error
type; the flight software imports nothing of the simulator. An import under ``if
TYPE_CHECKING:`` names a type for annotations only and is no dependency of the running code."""
from __future__ import annotations

import ast
from pathlib import Path

from conftest import ROOT

PACKAGES = {"marsis_sim": ROOT / "src/marsis_sim/marsis_sim", "marsis_adcs": ROOT / "src/marsis_adcs/marsis_adcs",
            "benchmarks": ROOT / "benchmarks"}
#: what physics/ may import from the rest of marsis_sim: the parameter layer and the error type
BELOW_PHYSICS = {"marsis_sim.params", "marsis_sim.keycheck", "marsis_sim.errors"}


def modules() -> dict[str, Path]:
    out = {}
    for pkg, d in PACKAGES.items():
        for f in d.rglob("*.py"):
            parts = [pkg, *f.relative_to(d).with_suffix("").parts]
            if parts[-1] == "__init__":
                parts = parts[:-1]
            out[".".join(parts)] = f
    return out


def _type_checking_nodes(tree) -> set[int]:
    skip = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            for sub in node.body:
                skip.update(id(n) for n in ast.walk(sub))
    return skip


def import_graph() -> dict[str, set[str]]:
    mods = modules()

    def resolve(cur: str, node) -> list[str]:
        names = []
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        else:
            base = node.module or ""
            if node.level:
                pkg = cur.split(".")
                pkg = pkg if mods[cur].name == "__init__.py" else pkg[:-1]
                pkg = pkg[:len(pkg) - node.level + 1]
                base = ".".join(pkg + ([base] if base else []))
            names = [base] + [f"{base}.{a.name}" for a in node.names]
        out = []
        for name in names:
            while name and name not in mods:
                name = name.rsplit(".", 1)[0] if "." in name else ""
            if name and name != cur:
                out.append(name)
        return out

    graph = {}
    for m, f in mods.items():
        tree = ast.parse(f.read_text())
        skip = _type_checking_nodes(tree)
        graph[m] = {w for node in ast.walk(tree) if isinstance(node, (ast.Import, ast.ImportFrom))
                    and id(node) not in skip for w in resolve(m, node)}
    return graph


def circles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan)."""
    index, low, stack, on, out, n = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = n[0]
        n[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))
    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_no_import_circles():
    g = import_graph()
    assert len(g) > 100
    assert circles(g) == []


def test_the_circle_finder_finds_a_planted_circle():
    g = import_graph()
    g["marsis_sim.physics.batch"] = g["marsis_sim.physics.batch"] | {"marsis_sim.physics.plant_model"}
    assert any("marsis_sim.physics.batch" in c and "marsis_sim.physics.plant_model" in c for c in circles(g))


def test_the_truth_model_imports_only_downward():
    g = import_graph()
    bad = {m: sorted(w for w in ws if w.startswith("marsis_sim.") and not w.startswith("marsis_sim.physics")
                     and w not in BELOW_PHYSICS)
           for m, ws in g.items() if m.startswith("marsis_sim.physics")}
    assert {m: w for m, w in bad.items() if w} == {}


def test_the_flight_software_imports_nothing_of_the_simulator():
    g = import_graph()
    assert {m: sorted(w for w in ws if w.startswith("marsis_sim"))
            for m, ws in g.items() if m.startswith("marsis_adcs") and any(w.startswith("marsis_sim") for w in ws)} == {}
