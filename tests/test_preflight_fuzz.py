"""Pre-flight fuzz (issue #7): a few hundred scenario files mutated at random (keys deleted,
renamed or added, values of the wrong type or out of range, YAML broken) go through the
pre-flight check; every one fails with one line that names the key (or, for broken YAML, the
line), and none leaves a directory behind. A sample goes through `marsis check` and `marsis
launch` too: exit 2, one line, nothing started."""
from __future__ import annotations

import copy
import random

import pytest
import yaml

from conftest import CONFIG, SCENARIOS, marsis_cli

BASE = yaml.safe_load((SCENARIOS / "paper_closed_loop_flex_2pct.yaml").read_text())
BASE["params_dir"] = str(CONFIG)
BASE["nodes"]["plant"]["overrides"] = {"loop": {"input_timeout_s": 5.0, "invalid_command": "hold"},
                                       "vehicle": {"damping_ratio": 0.05}}
BASE["nodes"]["disturbance"]["overrides"] = {"profile": {"amplitude_nm": 0.2, "start_s": 5.0}}
REQUIRED = [("name",), ("duration_s",), ("step_s",), ("nodes",), ("nodes", "plant")]
OUT_OF_RANGE = [(("duration_s",), -5.0), (("step_s",), 0.0), (("wall_timeout_s",), 0.01),
                (("domain_id",), 300), (("duration_s",), 0.05),          # not a whole number of steps
                (("nodes", "plant", "overrides", "loop", "input_timeout_s"), -1.0),
                (("nodes", "plant", "overrides", "loop", "invalid_command"), "explode"),
                (("nodes", "plant", "overrides", "vehicle", "damping_ratio"), 5.0),
                (("nodes", "disturbance", "overrides", "profile", "amplitude_nm"), 1e6)]


def paths(d, prefix=()):
    """Every key path of the mutable part (not inside a parameter-file list)."""
    for k, v in d.items():
        yield (*prefix, k)
        if isinstance(v, dict):
            yield from paths(v, (*prefix, k))


def get(d, p):
    for k in p[:-1]:
        d = d[k]
    return d


def typo(rng, k):
    k = str(k)
    i = rng.randrange(len(k))
    return rng.choice([k[:i] + k[i + 1:], k[:i] + "x" + k[i:], k + "s", k[:i] + k[i].upper() + k[i + 1:]]) or "x"


def wrong_type(v):
    if isinstance(v, bool):
        return "yes please"
    if isinstance(v, (int, float)):
        return "fast"
    if isinstance(v, str):
        return [1, 2]
    if isinstance(v, list):
        return 7
    return 3.5


def mutate(rng: random.Random):
    """(scenario text, the key or line the error must name)."""
    d = copy.deepcopy(BASE)
    kind = rng.choice(["rename", "add", "type", "range", "delete", "yaml"])
    if kind == "rename":
        p = rng.choice(list(paths(d)))
        parent = get(d, p)
        new = typo(rng, p[-1])
        if new in parent:
            new = new + "_x"
        parent[new] = parent.pop(p[-1])
        return yaml.safe_dump(d, sort_keys=False), new
    if kind == "add":
        maps = [()] + [p for p in paths(d) if isinstance(get(d, p)[p[-1]], dict)]
        p = rng.choice(maps)
        target = get(d, p)[p[-1]] if p else d
        key = rng.choice(["parms", "durration_s", "colour", "kp", "extra_setting"])
        target[key] = 1
        return yaml.safe_dump(d, sort_keys=False), key
    if kind == "type":
        leaves = [p for p in paths(d) if not isinstance(get(d, p)[p[-1]], dict)]
        p = rng.choice(leaves)
        get(d, p)[p[-1]] = wrong_type(get(d, p)[p[-1]])
        return yaml.safe_dump(d, sort_keys=False), p[-1]
    if kind == "range":
        p, v = rng.choice(OUT_OF_RANGE)
        parent = d
        for k in p[:-1]:
            parent = parent.setdefault(k, {})
        parent[p[-1]] = v
        return yaml.safe_dump(d, sort_keys=False), p[-1]
    if kind == "delete":
        p = rng.choice(REQUIRED)
        del get(d, p)[p[-1]]
        return yaml.safe_dump(d, sort_keys=False), p[-1]
    lines = yaml.safe_dump(d, sort_keys=False).splitlines()
    while True:                                     # a change that really breaks the YAML
        i = rng.randrange(1, len(lines))
        broken = list(lines)
        broken[i] = broken[i] + rng.choice([": [unclosed", " {a: 1", ": x: y", "\n\t- tab"])
        text = "\n".join(broken) + "\n"
        try:
            yaml.safe_load(text)
        except yaml.YAMLError:
            return text, "line"


@pytest.mark.parametrize("seed", range(6))
def test_every_mutated_scenario_fails_pre_flight_naming_the_key(tmp_path, seed):
    from marsis_sim.launch import Scenario
    from marsis_sim.params import ParameterError
    rng = random.Random(seed)
    for i in range(50):
        text, name = mutate(rng)
        f = tmp_path / f"s{seed}_{i}.yaml"
        f.write_text(text)
        out = tmp_path / f"out{seed}_{i}"
        with pytest.raises(ParameterError) as exc:
            Scenario.load(f, out)
        msg = str(exc.value)
        assert "\n" not in msg, msg
        if name == "line":
            assert "malformed YAML in" in msg and ", line " in msg, msg
        else:
            assert str(name) in msg, (name, msg, text)
        assert not out.exists()


def test_a_sample_through_the_command_line_exits_2_and_starts_nothing(tmp_path):
    rng = random.Random(99)
    for i in range(4):
        text, name = mutate(rng)
        f = tmp_path / f"c{i}.yaml"
        f.write_text(text)
        for cmd in (["check", str(f)], ["launch", str(f), "--out", str(tmp_path / f"bags{i}")]):
            r = marsis_cli(*cmd)
            assert r.returncode == 2, (cmd, r.stdout, r.stderr)
            assert r.stderr.count("\n") == 1 and r.stderr.startswith("marsis: error: "), r.stderr
            assert "started" not in r.stdout
        assert not (tmp_path / f"bags{i}").exists()
