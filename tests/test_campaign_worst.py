"""The worst-case search against the physical limit: over piecewise-constant pitch torques
within the doublet's amplitude, window and (or not) zero net momentum, differential evolution
and its refinement on the nonlinear plant come within 1 % of the linear program's limit; the
limit itself is checked against its own profile run on the nonlinear plant, and against
bounds that hold by construction."""
import re
import subprocess
import sys

import numpy as np
import pytest
import yaml

from conftest import ROOT

pytestmark = pytest.mark.integration
N = 4


def spec(d, n=N, pulse=3.0):
    base = yaml.safe_load((ROOT / "ros_ws/scenarios/worst_disturbance_base.yaml").read_text())
    base["duration_s"] = 40.0
    base["params_dir"] = str(ROOT / "ros_ws/config")
    base["nodes"]["disturbance"]["overrides"]["profile"].update(pulse_s=pulse, levels=[1.0] * (n // 2) + [-1.0] * (n // 2))
    (d / "base.yaml").write_text(yaml.safe_dump(base))
    names = [f"level_{i}" for i in range(n)]
    doc = {"campaign": {"name": "w", "scenario": "base.yaml", "requirements": "paper_closed_loop.yaml", "cases": 1,
                        "seed": 3, "batch_cases": 64},
           "dispersions": {nm: {"path": f"nodes.disturbance.profile.levels[{i}]",
                                "value": {"dist": "uniform", "low": -1.0, "high": 1.0}} for i, nm in enumerate(names)},
           "worst": {"zero_sum": [names]}}
    (d / "w.yaml").write_text(yaml.safe_dump(doc, sort_keys=False))
    return d / "w.yaml"


@pytest.fixture(scope="module")
def wspec(tmp_path_factory):
    return spec(tmp_path_factory.mktemp("worst"))


@pytest.mark.parametrize("zero_sum", [True, False])
def test_the_search_reaches_the_linear_programs_limit(wspec, tmp_path, zero_sum):
    """Peak pitch error: the search's worst case is within 1 % of the limit, with the zero
    net momentum constraint and without it (a bang-bang profile then); the report states
    the doublet as a fraction of the limit."""
    args = [sys.executable, "-m", "marsis_sim.cli", "campaign", "worst", str(wspec), "--metric",
            "axes.pitch.peak_error_deg", "--out", str(tmp_path / "out"), "--popsize", "8", "--maxiter", "10"]
    if not zero_sum:
        args.append("--unconstrained")
    r = subprocess.run(args, capture_output=True, text=True, timeout=600, cwd=ROOT)
    assert r.returncode == 0, r.stdout + r.stderr
    import json
    res = json.loads((tmp_path / "out" / "worst.json").read_text())
    lim = res["limit"]
    assert lim["zero_sum"] is zero_sum
    # the search (over its 4 levels) reaches its own levels' program; the limit is the program at
    # the control period, which no 4-level profile exceeds; the ratios are printed to 4 digits
    assert 0.99 <= lim["search"] / lim["limit_over_levels"] <= 1.01, r.stdout
    assert lim["search_fraction"] <= 1.01 and lim["levels_fraction"] <= 1 + 1e-12
    assert lim["step_s"] == 0.1 and len(lim["levels_at_step"]) == N * 30
    assert lim["limit_profile_fraction"] == pytest.approx(1.0, abs=2e-3)     # its profile, nonlinear plant
    assert lim["limit_zero_sum"] <= lim["limit_box"] + 1e-15
    assert "of the limit" in r.stdout and "the paper's doublet" in r.stdout
    assert "one level per 0.1 s control period" in r.stdout
    assert re.search(r"the search's worst: .* = \d\.\d{4} of the limit", r.stdout), r.stdout
    if zero_sum:
        assert abs(sum(res["draws"].values())) < 1e-9              # the constraint held
    else:
        assert lim["search"] > lim["limit_zero_sum"] * 1.01          # a net momentum gives more
    assert 0.5 < lim["doublet_fraction"] <= 1.01


def test_the_limit_is_reached_by_its_own_profile_on_the_nonlinear_plant(wspec):
    """The linear program's optimal profile, run on the nonlinear plant in process, peaks at
    the limit (to 1e-3: the linear model leaves out the orbit); no feasible profile drawn at
    random exceeds it; the box bound is the bang-bang profile's."""
    from marsis_sim.campaign.bound import bound_of, disturbance_bound, response_matrix
    from marsis_sim.campaign.case import base_scenario, build
    from marsis_sim.campaign.inprocess import prepare, run_batch
    from marsis_sim.campaign.spec import CampaignSpec
    s = CampaignSpec.load(wspec)
    sc = base_scenario(s)
    b = disturbance_bound(sc, "pitch", zero_sum=True)
    assert abs(b.levels.sum()) < 1e-9 and np.abs(b.levels).max() <= 1 + 1e-12
    G, a, _ = response_matrix(sc, "pitch")
    rng = np.random.default_rng(1)
    for _ in range(200):
        L = rng.uniform(-1, 1, N)
        L -= L.mean()
        if np.abs(L).max() <= 1:
            assert a * np.abs(G @ L).max() <= b.bound + 1e-12
    assert abs(a * np.abs(G @ b.levels_box).max() - b.bound_box) < 1e-12
    assert bound_of(G, a, False)[0] == pytest.approx(a * np.abs(G).sum(axis=1).max(), rel=1e-12)
    draws = {f"level_{i}": float(v) for i, v in enumerate(b.levels)}
    row = run_batch(s, [prepare(s, build(s, 0, draws=draws))])[0]
    assert row["m.axes.pitch.peak_error_deg"] == pytest.approx(b.bound, rel=1e-3)


def test_the_tip_limit_bounds_the_deflection_norm(wspec):
    from marsis_sim.campaign.bound import disturbance_bound
    from marsis_sim.campaign.case import base_scenario
    from marsis_sim.campaign.spec import CampaignSpec
    b = disturbance_bound(base_scenario(CampaignSpec.load(wspec)), "tip:dipole_plus_x", zero_sum=True)
    assert b.output.startswith("tip:dipole_plus_x:")
    assert b.bound <= b.norm_upper <= b.bound * 1.05          # one component dominates
    assert b.doublet <= b.bound + 1e-15


def test_the_limit_is_solved_at_the_control_period():
    """The wheels can change torque every control period: the limit is the program over one
    level per period, which no profile on the search's coarser intervals exceeds (each is one
    such profile). On the mass budget's vehicle, over the shipped 12 one-second intervals, the
    dipole tip's limit at 0.1 s is 0.54 % (zero net momentum) and 1.12 % (without) above the
    program over the 12 levels; the per-period optimum, run on the linear loop, reaches it."""
    from marsis_sim.campaign.bound import bound_of, disturbance_bound, response_matrix
    from marsis_sim.scenario.model import Scenario
    d = yaml.safe_load((ROOT / "ros_ws/scenarios/worst_disturbance_base.yaml").read_text())
    d["params_dir"] = str(ROOT / "ros_ws/config")
    d["nodes"]["plant"]["params"] = [p.replace("vehicle_calibrated.yaml", "vehicle.yaml") for p in d["nodes"]["plant"]["params"]]
    d["nodes"]["adcs"]["params"] = [p.replace("_calibrated", "_predictive") for p in d["nodes"]["adcs"]["params"]]
    sc = Scenario.from_dict(d, ROOT / "ros_ws/scenarios/predictive_worst.yaml")
    b = disturbance_bound(sc, "tip:dipole_plus_x")
    assert b.step_s == 0.1 and b.levels_step.size == 120
    assert b.bound_step / b.bound == pytest.approx(1.0054, abs=2e-4)
    assert b.bound_box_step / b.bound_box == pytest.approx(1.0112, abs=2e-4)
    assert abs(b.levels_step.sum()) < 1e-9 and np.abs(b.levels_step).max() <= 1 + 1e-9
    G, a, _ = response_matrix(sc, b.output.replace(":y", ":1"), per_step=True)
    assert a * np.abs(G @ b.levels_step).max() == pytest.approx(b.bound_step, rel=1e-9)
    # the coarse levels as a per-period profile give the coarse program's value exactly
    assert a * np.abs(G @ np.repeat(b.levels, 10)).max() == pytest.approx(b.bound, rel=1e-9)
    assert b.limit(True) == b.bound_step and b.limit(False) == b.bound_box_step
    p = disturbance_bound(sc, "pitch")
    assert p.bound_step >= p.bound * (1 - 1e-12) and bound_of(G, a, False)[0] == pytest.approx(b.bound_box_step)


def test_a_shipped_monte_carlo_spec_can_be_searched(tmp_path):
    """The fault campaign's spec as it ships: its fixed run length is held (never a search
    variable), its choices (which wheel fails, how) are searched by their index and come back
    as their values, and the worst case printed names each draw."""
    import json
    out = tmp_path / "w"
    r = subprocess.run([sys.executable, "-m", "marsis_sim.cli", "campaign", "worst", "paper_closed_loop_faults",
                        "--metric", "axes.pitch.peak_error_deg", "--out", str(out), "--popsize", "1",
                        "--maxiter", "0", "--refine", "1"], capture_output=True, text=True, timeout=600, cwd=ROOT)
    assert r.returncode == 0, r.stdout + r.stderr
    from marsis_sim.campaign import load
    df = load(out)
    assert len(df) >= 8 and (df["draw.run_length"] == 130.0).all()
    assert set(df["draw.failed_wheel"]) <= {"roll", "yaw", "pitch"} and df["draw.failed_wheel"].nunique() > 1
    res = json.loads((out / "worst.json").read_text())
    assert res["draws"]["run_length"] == 130.0 and res["draws"]["failed_wheel"] in ("roll", "yaw", "pitch")
    assert "draws: run_length = 130" in r.stdout and res["limit"] is None
    row = df[df["case"] == res["case"]].iloc[0]
    assert row["m.axes.pitch.peak_error_deg"] == pytest.approx(res["value"], rel=1e-12)


def test_each_row_of_a_search_is_its_own_points_with_several_batches_in_flight(tmp_path):
    """Six points in three batches on two workers, finishing in any order: every row carries
    its own point's draws, and its metric is that point's alone (run again as a batch of one),
    so no row is matched to another point."""
    from marsis_sim.campaign.case import build
    from marsis_sim.campaign.inprocess import prepare, run_batch
    from marsis_sim.campaign.spec import CampaignSpec
    from marsis_sim.campaign.worst import Evaluator, search_space
    (tmp_path / "s").mkdir()
    f = spec(tmp_path / "s")
    doc = yaml.safe_load(f.read_text())
    doc["campaign"]["batch_cases"] = 2
    f.write_text(yaml.safe_dump(doc, sort_keys=False))
    s = CampaignSpec.load(f)
    space, _, _ = search_space(s)
    out = tmp_path / "out"
    (out / "results").mkdir(parents=True)
    ev = Evaluator(s, out, "local", 2, None, "axes.pitch.peak_error_deg", space)
    rng = np.random.default_rng(3)
    try:
        points = [space.full(rng.uniform(space.lo, space.hi)) for _ in range(6)]
        rows = ev.rows_of(points)
    finally:
        ev.close()
    assert [r["case"] for r in rows] == list(range(6))
    peaks = []
    for p, r in zip(points, rows):
        assert {k: r[f"draw.{k}"] for k in p} == p
        alone = run_batch(s, [prepare(s, build(s, 0, draws=p))])[0]
        assert r["m.axes.pitch.peak_error_deg"] == alone["m.axes.pitch.peak_error_deg"]
        peaks.append(alone["m.axes.pitch.peak_error_deg"])
    assert len(set(peaks)) == 6                       # six different answers: a swap would show
