"""Bad campaign specs: every mistake is one line naming the key (and its line in the file),
`marsis campaign run` exits 2, and nothing is written."""
from pathlib import Path
import subprocess
import sys

import pytest
import yaml

from campaign_specs import BASE_DISPERSIONS, write_spec
from conftest import ROOT

MISTAKES = [
    # (change to the spec document, words the message must hold)
    (lambda d: d["campaign"].update(cases=0), "'campaign.cases' = 0: allowed an integer in [1, 1000000]"),
    (lambda d: d["campaign"].update(sampling="sobl"), "did you mean 'sobol'"),
    (lambda d: d["campaign"].update(batchcases=3), "unknown key 'campaign.batchcases': did you mean 'campaign.batch_cases'"),
    (lambda d: d["campaign"].update(scenario="nope.yaml"), "'campaign.scenario' = 'nope.yaml': no such file"),
    (lambda d: d["dispersions"].update(x={"path": "nodes.plant.vehicle.damping_ration", "value": {"dist": "fixed", "value": 0.02}}),
     "node 'plant' reads no parameter 'vehicle.damping_ration' (did you mean 'damping_ratio'?"),
    (lambda d: d["dispersions"].update(x={"path": "nodes.adcz.gains.pitch.kp_nm_per_rad", "scale": {"dist": "fixed", "value": 1.0}}),
     "the scenario runs no node 'adcz' (did you mean 'adcs'?"),
    (lambda d: d["dispersions"].update(x={"path": "faults.sensr.attitude_noise_rad", "value": {"dist": "fixed", "value": 0.0}}),
     "did you mean 'sensor'?"),
    (lambda d: d["dispersions"].update(x={"path": "nodes.plant.vehicle.damping_ratio", "value": {"dist": "uniform", "low": 0.5, "high": 0.1}}),
     "dispersions.x.value: low = 0.5 must be below high = 0.1"),
    (lambda d: d["dispersions"].update(x={"path": "nodes.plant.vehicle.damping_ratio", "value": {"dist": "uniform", "low": 0.01, "high": 5.0}}),
     "the dispersions at the high end of what they can draw"),
    # a refused end is said of its own dispersion, not of a normal one beside it
    (lambda d: d["dispersions"].update(x={"path": "nodes.plant.vehicle.damping_ratio", "value": {"dist": "uniform", "low": 0.01, "high": 5.0}},
                                       y={"path": "faults.sensor.attitude_bias_rad[2]", "value": {"dist": "normal", "mean": 0.0, "sigma": 4.8e-6}}),
     "the dispersions at the high end of what they can draw: "),
    (lambda d: d["dispersions"].update(x={"path": "nodes.plant.vehicle.damping_ratio", "value": {"dist": "normal", "mean": 0.03, "sigma": 0.01}}),
     "dispersions.x: a normal distribution can draw any value, and -0.07 (mean - 10 sigma) is refused"),
    (lambda d: d["dispersions"].update(x={"inertia": "nodes.plant.vehicle.bus.inertia_kgm2", "scale": {"dist": "uniform", "low": 0.2, "high": 3.0}}),
     "break the triangle inequality"),
    (lambda d: d["dispersions"].update(x={"path": "nodes.plant.vehicle.damping_ratio"}), "give one of value"),
    (lambda d: d.update(worst={"zero_sum": [["structural_damping", "nope"]]}), "no dispersion 'nope'"),
    (lambda d: d["campaign"].update(controller="no_such_module:f"), "cannot be loaded"),
    (lambda d: d["dispersions"].update(x={"path": "scenario.duraton_s", "value": {"dist": "fixed", "value": 10.0}}),
     "did you mean 'scenario.duration_s'"),
]


@pytest.mark.parametrize("change,words", MISTAKES, ids=[w[:40] for _, w in MISTAKES])
def test_a_spec_mistake_is_one_line_exit_2_and_nothing_written(tmp_path, change, words):
    f = write_spec(tmp_path, "bad", cases=4)
    doc = yaml.safe_load(f.read_text())
    doc["dispersions"] = dict(BASE_DISPERSIONS)
    change(doc)
    f.write_text(yaml.safe_dump(doc, sort_keys=False))
    out = tmp_path / "out"
    r = subprocess.run([sys.executable, "-m", "marsis_sim.cli", "campaign", "run", str(f), "--out", str(out)],
                       capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert r.returncode == 2, r.stdout + r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert words in lines[0], lines[0]
    assert str(f) in lines[0]
    assert not out.exists()


def test_a_dispersions_line_is_named(tmp_path):
    f = write_spec(tmp_path, "bad", cases=4)
    text = f.read_text().replace("low: 0.01", "low: 0.06")          # structural_damping: low above high
    f.write_text(text)
    r = subprocess.run([sys.executable, "-m", "marsis_sim.cli", "campaign", "run", str(f), "--dry-run"],
                       capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert r.returncode == 2
    line = next(i for i, t in enumerate(text.splitlines(), 1) if t.startswith("  structural_damping:"))
    assert f"{f}:{line}: dispersions.structural_damping" in r.stderr, r.stderr


def test_a_dry_run_shows_the_plan_and_writes_nothing(tmp_path):
    f = write_spec(tmp_path, "ok", cases=4)
    r = subprocess.run([sys.executable, "-m", "marsis_sim.cli", "campaign", "run", str(f), "--dry-run",
                        "--out", str(tmp_path / "out")], capture_output=True, text=True, timeout=120, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    assert "4 cases" in r.stdout and "structural_damping" in r.stdout
    assert not (tmp_path / "out").exists()


def test_a_campaigns_directory_is_found_from_any_directory(tmp_path, monkeypatch):
    """`marsis campaign report campaigns/NAME` (the README's words) from outside the
    repository: a relative path that is not there is the workspace's, where `campaign run`
    puts its results by default; one that is there is taken as it is."""
    import marsis_sim.workspace as ws
    from marsis_sim.campaign.cli import results_dir
    repo = tmp_path / "repo"
    (repo / "campaigns" / "pc").mkdir(parents=True)
    monkeypatch.setattr(ws, "root", lambda: repo)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    assert results_dir("campaigns/pc") == repo / "campaigns" / "pc"
    (elsewhere / "campaigns" / "pc").mkdir(parents=True)
    assert results_dir("campaigns/pc") == Path("campaigns/pc")             # the one here wins
    assert results_dir("campaigns/none") == Path("campaigns/none")         # (then said missing)
