"""The campaign report's statistics against their closed forms and published values, and the
report of a small campaign against its own rows."""
import math

import numpy as np
import pytest
import yaml
from scipy import stats

from marsis_sim.campaign.stats import cases_needed, clopper_pearson, reliability_lower_bound


def test_the_success_run_theorem_gives_the_issues_1109_cases():
    """R = 0.9973 at 95 % with no failure takes 1109 cases; 1109 passes of 1109 demonstrate
    (1 - 0.95)^(1/1109) = 0.997302."""
    assert cases_needed(0.9973, 0.95) == 1109
    assert reliability_lower_bound(1109, 1109, 0.95) == pytest.approx(0.05 ** (1 / 1109), rel=1e-12)
    assert reliability_lower_bound(1109, 1109, 0.95) > 0.9973 > reliability_lower_bound(1108, 1108, 0.95)
    assert cases_needed(0.90, 0.90) == 22                     # the textbook 0.9/0.9: 22 cases
    assert cases_needed(0.95, 0.95) == 59


def test_failures_allowed_need_the_binomial_tail():
    """With f failures the least n with P(X <= f) <= 1 - C (checked against the binomial
    directly, either side of n): 0.99 at 95 % takes 299, 473, 628 cases for 0, 1, 2 failures."""
    for f, n_known in ((0, 299), (1, 473), (2, 628)):
        n = cases_needed(0.99, 0.95, f)
        assert n == n_known
        assert stats.binom.cdf(f, n, 0.01) <= 0.05 < stats.binom.cdf(f, n - 1, 0.01)


def test_clopper_pearson_is_exact():
    """Known values (0 of 10: [0, 0.3085]; 5 of 10: [0.1871, 0.8129]) and coverage at least
    the level over a range of true rates."""
    assert clopper_pearson(0, 10) == (0.0, pytest.approx(0.30850, abs=1e-5))
    lo, hi = clopper_pearson(5, 10)
    assert (lo, hi) == (pytest.approx(0.18709, abs=1e-5), pytest.approx(0.81291, abs=1e-5))
    n = 40
    for p in (0.5, 0.8, 0.95, 0.99):
        k = np.arange(n + 1)
        covered = np.array([clopper_pearson(int(x), n)[0] <= p <= clopper_pearson(int(x), n)[1] for x in k])
        assert stats.binom.pmf(k, n, p)[covered].sum() >= 0.95
    assert reliability_lower_bound(95, 100, 0.95) == pytest.approx(stats.beta.ppf(0.05, 95, 6), rel=1e-12)


@pytest.mark.integration
def test_the_report_of_a_campaign_matches_its_rows(tmp_path):
    """Pass counts, rates and percentiles in the report are those of the rows; the figures
    are written; the worst cases are the lowest margins; a dispersion that drives a margin
    ranks first (the pitch rate gain, for the peak pitch error)."""
    import subprocess
    import sys
    from campaign_specs import write_spec
    from conftest import ROOT
    from marsis_sim.campaign import load
    from marsis_sim.campaign.report import build_report
    disp = {"run_length": {"path": "scenario.duration_s", "value": {"dist": "fixed", "value": 70.0}},
            "structural_damping": {"path": "nodes.plant.vehicle.damping_ratio",
                                   "value": {"dist": "uniform", "low": 0.005, "high": 0.05}},
            "pitch_kd": {"path": "nodes.adcs.gains.pitch.kd_nms_per_rad",
                         "scale": {"dist": "uniform", "low": 0.2, "high": 1.5}},
            "doublet_start": {"path": "nodes.disturbance.profile.start_s",
                              "value": {"dist": "uniform", "low": 2.0, "high": 3.0}}}
    f = write_spec(tmp_path, "rep", cases=24, dispersions=disp)
    out = tmp_path / "out"
    r = subprocess.run([sys.executable, "-m", "marsis_sim.cli", "campaign", "run", str(f), "--out", str(out), "--quiet"],
                       capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    r = subprocess.run([sys.executable, "-m", "marsis_sim.cli", "campaign", "report", str(out)],
                       capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    assert (out / "report" / "report.md").is_file() and list((out / "report" / "figures").glob("req_*.png"))
    df = load(out)
    rep = build_report(out)
    every = rep["requirements"][0]
    assert every["passed"] == int(df["passed"].sum()) and every["cases"] == 24
    name = "peak pointing error, pitch"
    row = next(x for x in rep["requirements"] if x["requirement"] == name)
    assert row["passed"] == int(df[f"req.{name}.passed"].sum())
    assert row["ci95"] == clopper_pearson(row["passed"], 24)
    m = next(x for x in rep["metrics"] if x["metric"] == "axes.pitch.peak_error_deg")
    assert m["p50"] == pytest.approx(float(np.median(df["m.axes.pitch.peak_error_deg"])), rel=1e-12)
    worst = rep["worst"][name]
    assert worst[0]["margin"] == pytest.approx(float(df[f"req.{name}.margin"].min()), rel=1e-12)
    sens = rep["sensitivity"][name]
    assert sens[0][0] == "pitch_kd" and sens[0][1] > 0.5       # more damping gain, a smaller peak: more margin
    assert not math.isnan(sens[0][1])
    assert "every requirement" in r.stdout


@pytest.mark.integration
def test_sobol_indices_of_a_saltelli_design_rank_the_driving_dispersion(tmp_path):
    """sampling: saltelli runs cases x (2 D + 2) cases; the report's Sobol indices (SALib) put
    the pitch rate gain, which sets the peak pitch error, far above the doublet's start,
    which does not (it only shifts the response in time)."""
    import subprocess
    import sys
    from campaign_specs import write_spec
    from conftest import ROOT
    from marsis_sim.campaign.report import build_report
    disp = {"run_length": {"path": "scenario.duration_s", "value": {"dist": "fixed", "value": 20.0}},
            "pitch_kd": {"path": "nodes.adcs.gains.pitch.kd_nms_per_rad", "scale": {"dist": "uniform", "low": 0.5, "high": 1.5}},
            "doublet_start": {"path": "nodes.disturbance.profile.start_s", "value": {"dist": "uniform", "low": 0.0, "high": 0.5}}}
    f = write_spec(tmp_path, "sob", cases=16, dispersions=disp, sampling="saltelli", batch_cases=32)
    out = tmp_path / "out"
    r = subprocess.run([sys.executable, "-m", "marsis_sim.cli", "campaign", "run", str(f), "--out", str(out), "--quiet"],
                       capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert r.returncode == 0, r.stderr
    rep = build_report(out)
    assert rep["cases"] == 16 * (2 * 3 + 2)                     # three dimensions, one of them fixed
    sob = {n: (s1, st) for n, s1, st in rep["sobol"]["peak pointing error, pitch"]}
    assert sob["pitch_kd"][1] > 0.8 and sob["pitch_kd"][1] > 10 * abs(sob["doublet_start"][1])


def test_a_flown_campaign_reports_its_pointing_in_the_three_interpretations(tmp_path):
    """24 cases of 40 s of the flown doublet (the trackers' noise dispersed): the report's ensemble
    level of the knowledge error is the order statistic of the cases' maxima that the rows
    hold, its mixed level lies within a bin above the exact order statistic of every case's
    samples pooled (recomputed here from the rows' histograms' totals), its temporal level is
    the worst case's; a requirement stated over the campaign (ensemble, mixed) is judged once
    in the report and never per case, and one the campaign cannot support fails as not
    evaluable."""
    import json
    from campaign_specs import write_spec
    from marsis_sim.analysis.pointing_stats import quantile_bound
    from marsis_sim.campaign import load
    from marsis_sim.campaign.report import build_report, markdown
    from marsis_sim.campaign.run import run_campaign
    from marsis_sim.campaign.spec import CampaignSpec
    req = tmp_path / "req.yaml"
    req.write_text(yaml.safe_dump({"requirements": {"pointing": [
        {"index": "AKE", "axis": "los", "probability": 0.8, "confidence": 0.95, "interpretation": "ensemble",
         "max_arcsec": 60.0},
        {"index": "AKE", "axis": "los", "probability": 0.95, "confidence": 0.95, "interpretation": "mixed",
         "max_arcsec": 60.0},
        {"index": "APE", "axis": "los", "probability": 0.997, "confidence": 0.95, "interpretation": "ensemble",
         "max_arcsec": 3600.0}]}}))
    disp = {"run_length": {"path": "scenario.duration_s", "value": {"dist": "fixed", "value": 40.0}},
            "tracker_noise": {"paths": ["nodes.sensors.star_trackers.str_a.noise_cross_boresight_rad",
                                        "nodes.sensors.star_trackers.str_b.noise_cross_boresight_rad"],
                              "scale": {"dist": "uniform", "low": 0.5, "high": 2.0}}}
    f = write_spec(tmp_path, "flownrep", cases=24, dispersions=disp, scenario="flown_closed_loop_flex_2pct.yaml",
                   requirements=str(req), batch_cases=8)
    out = tmp_path / "out"
    run_campaign(CampaignSpec.load(f, None), out, quiet=True)
    df = load(out)
    assert len(df) == 24 and (df["status"] == "ok").all()
    # the dispersed figures as the sensors' models hold them; each case its own noise seeds
    for t in ("str_a", "str_b"):
        col = f"applied.tracker_noise.nodes.sensors.star_trackers.{t}.noise_cross_boresight_rad"
        np.testing.assert_allclose(df[col], 1.5e-5 * df["draw.tracker_noise"], rtol=1e-15)
    from marsis_sim.campaign.case import build
    spec = CampaignSpec.load(f, None)
    seeds = [build(spec, c).scenario["nodes"]["sensors"]["overrides"] for c in range(3)]
    paths = [("gyros", "seed"), ("star_trackers", "str_a", "seed"), ("star_trackers", "str_b", "seed"),
             ("sun_sensors", "css_minus_x", "seed"), ("sun_sensors", "css_plus_x", "seed")]

    def get(d, keys):
        for k in keys:
            d = d[k]
        return d
    for keys in paths:
        got = [get(o, keys) for o in seeds]
        assert len(set(got)) == 3 and all(0 <= x < 2**31 for x in got), keys    # each case its own noise
    assert seeds[0] == build(spec, 0).scenario["nodes"]["sensors"]["overrides"]  # and the same again
    assert not any("AKE" in c and c.startswith("req.") for c in df.columns)      # never judged per case
    rep = build_report(out)
    ake = next(i for i in rep["pointing"]["indices"] if i["key"] == "AKE_los")
    assert ake["evaluable_cases"] == 24
    largest = df["m.pointing.AKE_los.largest_arcsec"].to_numpy()
    assert ake["ensemble"] is None and "at least 998 needed" in ake["ensemble_detail"]   # 24 cases: not 99.7 %
    assert ake["temporal"] is None or ake["temporal"] == pytest.approx(float(df["m.pointing.AKE_los.level_arcsec"].max()))
    r = {x["requirement"]: x for x in rep["pointing"]["requirements"]}
    ens = r["AKE, line of sight, 80 % ensemble, 95 % confidence"]
    assert ens["measured_arcsec"] == quantile_bound(largest, 0.8, 0.95)[0] and ens["passed"] == (ens["measured_arcsec"] <= 60)
    ms = [json.loads(s)["pointing"]["indices"]["AKE_los"] for s in df["metrics_json"]]
    mix = r["AKE, line of sight, 95 % mixed, 95 % confidence"]
    n, ne = sum(m["samples"] for m in ms), int(sum(m["independent_samples"] for m in ms))
    assert n > 24 * 300 and 59 <= ne < 998              # enough for 95 % at 95 %, pooled (not for 99.7 %)
    from marsis_sim.analysis.pointing_stats import mixed_from_histograms
    assert mix["measured_arcsec"] == mixed_from_histograms([m["histogram"] for m in ms], [m["samples"] for m in ms],
                                                           [m["independent_samples"] for m in ms],
                                                           [m["largest_arcsec"] for m in ms], 0.95, 0.95).level
    assert 0 < mix["measured_arcsec"] <= float(largest.max())
    per_case = df["m.pointing.AKE_los.level_arcsec"].dropna()
    assert per_case.empty or mix["measured_arcsec"] >= float(np.median(per_case)) / 1.06
    ape = r["APE, line of sight, 99.7 % ensemble, 95 % confidence"]
    assert ape["measured_arcsec"] is None and not ape["passed"] and "cannot bound" in ape["detail"]
    text = markdown(rep)
    assert "## Pointing (ECSS-E-ST-60-10C)" in text and "| AKE_los |" in text and "95 % mixed" in text
