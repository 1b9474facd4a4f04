"""The two tiers of one case definition: a case run in process and the same case through ROS
(`marsis campaign rerun`, and a campaign of the ros tier) give the same metrics, to the bit:
with sensor faults, with command delays and drops, and with a user's controller that has
both forms (examples/pd_controller)."""
import json
import subprocess
import sys

import numpy as np
import pytest

from campaign_specs import write_spec
from conftest import ROOT

pytestmark = pytest.mark.integration


def cli(*args, timeout=300):
    return subprocess.run([sys.executable, "-m", "marsis_sim.cli", *args], capture_output=True, text=True,
                          timeout=timeout, cwd=ROOT)


FAULTS = {
    "run_length": {"path": "scenario.duration_s", "value": {"dist": "fixed", "value": 25.0}},
    "attitude_noise": {"path": "faults.sensor.attitude_noise_rad", "value": {"dist": "uniform", "low": 1e-6, "high": 3e-6}},
    "rate_bias": {"path": "faults.sensor.rate_bias_rad_s[2]", "value": {"dist": "normal", "mean": 0.0, "sigma": 1e-7}},
    "delay": {"path": "faults.command_delay_steps", "value": {"dist": "choice", "values": [1, 2]}},
    "drops": {"path": "faults.command_drop.probability", "value": {"dist": "uniform", "low": 0.02, "high": 0.1}},
    "doublet_start": {"path": "nodes.disturbance.profile.start_s", "value": {"dist": "uniform", "low": 2.0, "high": 4.0}},
}


def test_a_case_with_faults_replays_through_ros_to_the_bit(tmp_path):
    """Sensor noise and bias, a command delay and drops: the ROS replay of an in-process case
    (its bag, its verdict, its figures) has the row's metrics, every number equal."""
    f = write_spec(tmp_path, "faulty", cases=3, dispersions=FAULTS)
    out = tmp_path / "out"
    r = cli("campaign", "run", str(f), "--out", str(out), "--quiet")
    assert r.returncode == 0, r.stderr
    r = cli("campaign", "rerun", str(out), "1", "--quiet")
    assert r.returncode == 0, r.stdout + r.stderr
    assert "bit for bit" in r.stdout
    cmp_ = json.loads((out / "rerun" / "case_00001" / "comparison.json").read_text())
    assert cmp_["differences"] == [] and cmp_["numbers"] > 30
    assert list((out / "rerun" / "case_00001" / "figures").glob("*.png"))
    from marsis_sim.bag.dataset import open_bag
    bag = open_bag(out / "rerun" / "case_00001" / "faulty_case_00001")
    codes = set(bag["/marsis/events"]["code"].tolist())
    assert {"fault_delay", "fault_drop"} <= codes                  # the faults acted in the ROS run


def test_a_ros_tier_campaign_gives_the_in_process_rows(tmp_path):
    """Two cases at once through ROS (each on its own domain), the failing cases' bags kept
    only: their metrics are the in-process campaign's, bit for bit."""
    from marsis_sim.campaign import load
    disp = {k: v for k, v in FAULTS.items() if k in ("run_length", "attitude_noise", "doublet_start")}
    fi = write_spec(tmp_path / "a", "tiers", cases=2, dispersions=disp)
    fr = write_spec(tmp_path / "b", "tiers", cases=2, dispersions=disp, tier="ros", keep_bags="failed")
    for f, out in ((fi, tmp_path / "inproc"), (fr, tmp_path / "ros")):
        r = cli("campaign", "run", str(f), "--out", str(out), "--quiet", "--workers", "2")
        assert r.returncode == 0, r.stdout + r.stderr
    a, b = load(tmp_path / "inproc"), load(tmp_path / "ros")
    assert (b["status"] == "ok").all(), b["reason"].tolist()
    for i in range(2):
        assert json.loads(a["metrics_json"][i])["axes"] == json.loads(b["metrics_json"][i])["axes"]
        for c in [c for c in a.columns if c.startswith(("m.", "req.", "applied.", "draw."))]:
            x, y = a[c][i], b[c][i]
            assert x == y or (isinstance(x, float) and np.isnan(x) and np.isnan(y)), c
    kept = [bool(p) for p in b["bag"]]
    assert kept == [not p for p in b["passed"]]


def test_a_user_controller_runs_in_both_tiers(tmp_path):
    """examples/pd_controller: its law in process (pd_law.py:controller) and its node through
    ROS (pd_controller.py) on the same case: the same metrics, to the bit."""
    spec = (ROOT / "examples" / "pd_controller" / "campaign.yaml").read_text()
    spec = spec.replace("value: 130.0", "value: 25.0").replace("low: 8.0, high: 12.0", "low: 2.0, high: 4.0")
    d = tmp_path / "pd"
    d.mkdir()
    for name in ("pd_law.py", "pd_controller.py", "gains.yaml"):
        (d / name).write_text((ROOT / "examples" / "pd_controller" / name).read_text())
    (d / "campaign.yaml").write_text(spec)
    out = tmp_path / "out"
    r = cli("campaign", "run", str(d / "campaign.yaml"), "--out", str(out), "--cases", "2", "--quiet")
    assert r.returncode == 0, r.stderr
    r = cli("campaign", "rerun", str(out), "0", "--quiet")
    assert r.returncode == 0, r.stdout + r.stderr
    assert "bit for bit" in r.stdout


def test_a_flown_case_replays_through_ros_to_the_bit(tmp_path):
    """A campaign of the flown doublet (the sensors node's figures dispersed: the trackers'
    noise, the gyros' angle random walk): the case run in process (the sensors library, the
    flight software's flown form) and its replay through ROS (the sensors node, the ADCS
    estimating on board) give the same metrics, every number equal."""
    disp = {"run_length": {"path": "scenario.duration_s", "value": {"dist": "fixed", "value": 15.0}},
            "tracker_noise": {"path": "nodes.sensors.star_trackers.str_a.noise_cross_boresight_rad",
                              "value": {"dist": "uniform", "low": 1e-5, "high": 3e-5}},
            "gyro_arw": {"path": "nodes.sensors.gyros.angle_random_walk_rad_sqrt_s",
                         "scale": {"dist": "uniform", "low": 0.5, "high": 2.0}}}
    f = write_spec(tmp_path, "flown", cases=2, dispersions=disp, scenario="flown_closed_loop_flex_2pct.yaml")
    out = tmp_path / "out"
    r = cli("campaign", "run", str(f), "--out", str(out), "--quiet")
    assert r.returncode == 0, r.stdout + r.stderr
    r = cli("campaign", "rerun", str(out), "1", "--quiet")
    assert r.returncode == 0, r.stdout + r.stderr
    assert "bit for bit" in r.stdout
    cmp_ = json.loads((out / "rerun" / "case_00001" / "comparison.json").read_text())
    assert cmp_["differences"] == [] and cmp_["numbers"] > 30
    from marsis_sim.bag.dataset import open_bag
    bag = open_bag(out / "rerun" / "case_00001" / "flown_case_00001")
    assert "/marsis/adcs/estimate" in bag and len(bag["/marsis/sensors/gyro"]) == 150
