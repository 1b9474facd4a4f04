"""The booms' share of the pointing error (campaign.boom_share): each run beside its twin with
the booms held rigid (vehicle.modes_per_boom: 0)."""
from __future__ import annotations

import numpy as np
import pytest

from conftest import ROOT


def test_the_rigid_twin_is_the_same_vehicle_without_its_modes():
    """No flexible mode, no tip deflection, the same mass, centre of mass and inertia (the
    booms rigidly attached), and the same rigid-body dynamics as the flexible vehicle's in the
    limit its modes leave alone: the compiled step equals the Python reference to the bit."""
    from marsis_sim.params import plant_parameters
    from marsis_sim.physics.batch import PlantBatch
    from marsis_sim.physics.plant_model import PlantModel
    flex = PlantModel(plant_parameters("calibrated"))
    rig = PlantModel(plant_parameters("calibrated", vehicle={"modes_per_boom": 0}))
    vf, vr = flex.sc.vehicle, rig.sc.vehicle
    assert vr.n_modes == 0 and vf.n_modes == 60
    assert vr.mass_kg == vf.mass_kg
    np.testing.assert_array_equal(vr.inertia_kgm2, vf.inertia_kgm2)
    runs = []
    for reference in (False, True):
        pb = PlantBatch([PlantModel(plant_parameters("calibrated", vehicle={"modes_per_boom": 0}))])
        pb.reference = reference
        pb.prepare(0.1)
        U = np.random.default_rng(1).normal(0.0, 0.05, (40, 1, 3))
        for k in range(40):
            pb.step(0.1, U[k])
        o = pb.outputs()
        runs.append((pb.X.copy(), np.asarray(o.boom_tip_deflection_body_m)))
    assert np.array_equal(runs[0][0], runs[1][0])
    assert np.all(runs[0][1] == 0.0) and np.all(runs[1][1] == 0.0)


def test_the_booms_share_of_the_paper_doublet(installed_kernel):
    """The paper's closed-loop doublet beside its rigid twin: the booms' contribution is the
    index of the difference of the two attitudes; the flexible run's largest error is at most
    the rigid one's plus the contribution's (rotations compose: the triangle inequality to
    second order); roll and yaw, which the doublet leaves alone, get no share; the pitch
    doublet's booms account for a large part of its APE (measured 45-50 %), which is what the
    paper's 'negligible' must be read against."""
    from marsis_sim.analysis.pointing_run import default_pointing, evaluate_indices, relative_error_rad
    from marsis_sim.campaign.boom_share import _series, boom_share, rigid_twin
    from marsis_sim.campaign.case import Case, _absolute
    from marsis_sim.campaign.spec import CampaignSpec
    spec = CampaignSpec.load(ROOT / "ros_ws/campaigns/paper_closed_loop.yaml")
    res = boom_share(spec)
    nom = res["cases"][0]
    assert nom["case"] == "nominal" and res["sensors"] == "ideal"
    ix = nom["indices"]
    assert ix["APE_roll"]["share"] is None and ix["APE_yaw"]["share"] is None       # rounding, not motion
    assert 0.3 < ix["APE_pitch"]["share"] < 0.7 and 0.2 < ix["RPE_1s_pitch"]["share"] < 0.7
    assert ix["APE_pitch"]["rigid_arcsec"] > ix["APE_pitch"]["flexible_arcsec"] > 300.0
    c = Case(-1, {}, _absolute(spec, spec.scenario))
    flex, rig = _series(spec, c, {}), _series(spec, Case(-1, {}, rigid_twin(c.scenario)), {})
    assert np.all(rig.tip_deflection_body_m == 0.0) and np.abs(flex.tip_deflection_body_m).max() > 0.05
    b, specs = default_pointing()
    e = relative_error_rad(flex.euler_rad, rig.euler_rad)
    f = evaluate_indices(flex.t_s, flex.euler_rad, specs, b)["APE_pitch"]
    r = evaluate_indices(flex.t_s, rig.euler_rad, specs, b)["APE_pitch"]
    d = evaluate_indices(flex.t_s, flex.euler_rad, specs, b, error_rad=e)["APE_pitch"]
    assert d["sample_level_arcsec"] == ix["APE_pitch"]["booms_arcsec"]
    assert f["largest_arcsec"] <= (r["largest_arcsec"] + d["largest_arcsec"]) * (1 + 1e-6)
    assert abs(e[:, 2]).max() > 1e-4 and abs(e[:, 0]).max() < 1e-12                # pitch alone


def test_a_rigid_plant_has_no_booms_to_hold(tmp_path):
    import yaml
    from marsis_sim.campaign.boom_share import boom_share
    from marsis_sim.campaign.spec import CampaignSpec
    from marsis_sim.params import ParameterError
    doc = yaml.safe_load((ROOT / "ros_ws/campaigns/paper_closed_loop.yaml").read_text())
    doc["campaign"].update(scenario=str(ROOT / "ros_ws/scenarios/paper_closed_loop_rigid.yaml"),
                           requirements=str(ROOT / "ros_ws/requirements/paper_closed_loop.yaml"))
    doc["dispersions"] = {k: v for k, v in doc["dispersions"].items() if "plant" not in str(v) and "adcs" not in str(v)}
    f = tmp_path / "r.yaml"
    f.write_text(yaml.safe_dump(doc))
    with pytest.raises(ParameterError, match="the plant is rigid"):
        boom_share(CampaignSpec.load(f))


def test_bad_input_is_one_line_before_anything_runs(tmp_path):
    from conftest import marsis_cli
    for args, msg in ((["nonexist"], "no shipped spec of that name: shipped: fdir_false_alarms, fdir_wheel_failures, flown_closed_loop"),
                      (["paper_closed_loop", "--cases", "-1"], "--cases = -1: allowed 0 or more"),
                      (["paper_closed_loop", "--json", str(tmp_path / "no" / "x.json")], "does not exist")):
        r = marsis_cli("campaign", "booms", *args, timeout=60)
        assert r.returncode == 2 and msg in r.stderr and r.stdout == "", (args, r.stderr)
        assert len(r.stderr.strip().splitlines()) == 1
