"""The curated mutations of `make mutate` still apply to the code (a check of seconds, no
mutant run): a refactor that moves the arithmetic a mutation targets fails here, in CI, and
not months later when somebody runs `make mutate`."""
import importlib.util

import yaml

from conftest import ROOT


def _runner():
    spec = importlib.util.spec_from_file_location("mutation_run", ROOT / "tools" / "mutation" / "run.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_every_curated_mutation_applies():
    run = _runner()
    assert run.mutation_problems() == []
    muts = yaml.safe_load((ROOT / "tools/mutation/domain_mutations.yaml").read_text())["mutations"]
    assert len(muts) >= 38 and all(m.get("checks") for m in muts)


def test_a_mutation_that_no_longer_applies_is_named_with_the_others(tmp_path):
    run = _runner()
    (tmp_path / "a.py").write_text("x = 1\ny = 2\ny = 2\n")
    (tmp_path / "m.yaml").write_text(yaml.safe_dump({"mutations": [
        {"id": "ok", "file": "a.py", "find": "x = 1", "replace": "x = 2", "checks": "-"},
        {"id": "moved", "file": "a.py", "find": "z = 3", "replace": "z = 4", "checks": "-"},
        {"id": "twice", "file": "a.py", "find": "y = 2", "replace": "y = 3", "checks": "-"},
        {"id": "gone", "file": "b.py", "find": "x", "replace": "y", "checks": "-"}]}))
    bad = run.mutation_problems(tmp_path / "m.yaml", tmp_path)
    assert [b.split(":")[0] for b in bad] == ["mutation moved", "mutation twice", "mutation gone"]
    assert "occurs 0 times" in bad[0] and "occurs 2 times" in bad[1] and "no file b.py" in bad[2]
