"""The wheels' FDIR (marsis_adcs.fdir, marsis_adcs.software): its residual against an analytic
wheel, each failure kind on each of the four wheels at the periapsis doublet (detected in the
stated time, the right wheel isolated, the pointing kept on three wheels), no isolation in the
nominal run, the same numbers through ROS as in process, and bad parameters named."""
from __future__ import annotations

import numpy as np
import pytest
import yaml

from conftest import CONFIG, ROOT

SCENARIO = ROOT / "ros_ws/scenarios/fdir_wheel_failure.yaml"
#: the stated detection times at the doublet, from the failure [s]: a seized wheel shows its lost
#: momentum at once, a dead drive the impulse it did not take, a friction growing at 0.05 N m/s
#: its impulse ~0.7 s later; each then needs the persistence (0.3 s) and a step
DETECTION_S = {"stuck": 0.5, "no_torque": 0.6, "friction": 1.2}
KINDS = {"stuck": {}, "no_torque": {}, "friction": {"growth_nm_per_s": 0.05}}


def monitor(**over):
    from marsis_adcs.allocation import WheelConfig
    from marsis_adcs.config import load_params_files
    from marsis_adcs.fdir import WheelFdirParams, WheelMonitor
    p = load_params_files([CONFIG / f for f in ("spacecraft.yaml", "wheels_four.yaml", "fdir.yaml")])
    p["fdir"]["wheels"].update(over)
    return WheelMonitor(WheelFdirParams.from_dict(p), WheelConfig.from_dict(p), 0.2, 0.1), p


def test_a_healthy_wheels_residual_is_zero_whatever_the_bus_does_and_a_dead_one_is_isolated():
    """The absolute spin momentum changes by exactly u dt: a wheel integrated so, under a
    tumbling bus and random commands, leaves residuals at round-off (1e-15 N m s) for 200
    steps; then wheel 2's drive dies (its momentum no longer follows the commands): isolated
    after the persistence, the others untouched, and the residual is the impulse it missed."""
    mon, _ = monitor()
    rng = np.random.default_rng(3)
    A = mon.wheels.axes_body
    H = rng.normal(0.0, 2.0, 4)                       # absolute spin momenta [N m s]
    worst, iso, k_dead = 0.0, None, 200
    for k in range(260):
        w = rng.normal(0.0, 0.01, 3)                  # the bus's rate, anything
        h_rel = H - 0.2 * (A.T @ w)
        got = mon.observe(k, h_rel, w)
        if got is not None:
            iso = got
            break
        worst = max(worst, max(abs(r) for r in mon.residual_nms)) if k < k_dead else worst
        u = rng.normal(0.0, 0.2, 4)
        if k >= k_dead:
            u[2] = 0.2                                # asked of the dead wheel: 0.02 N m s a step missed
        mon.commanded(u)
        applied = u.copy()
        if k >= k_dead:
            applied[2] = 0.0
        H = H + applied * 0.1
    assert worst < 1e-13
    assert iso is not None and iso.wheel == 2 and iso.reconfigured
    assert iso.step - k_dead <= mon.persist + 2          # the first step the missed impulse shows, plus 3
    assert abs(iso.residual_nms[2]) > 0.01 and max(abs(iso.residual_nms[i]) for i in (0, 1, 3)) < 1e-13


def test_bad_fdir_parameters_name_the_key():
    from marsis_adcs.config import ConfigError
    with pytest.raises(ConfigError, match=r"'fdir.wheels.persistence_s' = 1.0 must be below 'fdir.wheels.window_s'"):
        monitor(persistence_s=1.0)
    with pytest.raises(ConfigError, match=r"'fdir.wheels.threshold_nms' = -1"):
        monitor(threshold_nms=-1)
    with pytest.raises(ConfigError, match=r"'fdir.wheels.enabled' = 'yes'"):
        monitor(enabled="yes")


def scenario(tmp_path, failure: dict | None, name: str = "f"):
    from helpers.inprocess import shipped_scenario
    return shipped_scenario("fdir_wheel_failure", tmp_path / "bags", name=name,
                            faults={"wheel_failure": failure} if failure else {})


def in_process(sc):
    from helpers.inprocess import run_scenario_in_process
    return run_scenario_in_process(sc)


def verdicts(sc, tr):
    """The run's verdicts on fdir_wheel_failure.yaml's requirements, by name."""
    from marsis_sim.analysis.run_metrics import analyze, series_from_trajectory
    from marsis_sim.bag.run_record import completed
    from marsis_sim.scenario.derived import run_plan
    from marsis_sim.sil.requirements import evaluate, load_requirements, thresholds
    req = load_requirements(ROOT / "ros_ws/requirements/fdir_wheel_failure.yaml")
    from marsis_sim.physics.plant_model import PlantModel
    from marsis_sim.scenario.derived import plant_parameters
    names = PlantModel(plant_parameters(sc)).wheel_names
    m = analyze(series_from_trajectory(tr, names, (), completed(run_plan(sc))), thresholds(req))
    return {v.requirement: v for v in evaluate(req, m, 10.0)}, m


_NOMINAL: dict = {}


@pytest.fixture
def nominal(tmp_path, installed_kernel):
    """The run without a failure (made once; the compiled kernel plugged as for every run here)."""
    if "run" not in _NOMINAL:
        _NOMINAL["run"] = in_process(scenario(tmp_path, None))
    return _NOMINAL["run"]


@pytest.mark.parametrize("kind", list(KINDS))
@pytest.mark.parametrize("wheel", ["rw_1", "rw_2", "rw_3", "rw_4"])
def test_each_failure_on_each_wheel_is_isolated_in_time_and_the_pointing_kept(tmp_path, nominal, installed_kernel,
                                                                              kind, wheel):
    """At t = 12 s, in the doublet's first pulse: the failed wheel, and it alone, is isolated
    within DETECTION_S[kind]; the run then meets fdir_wheel_failure.yaml's pointing bounds on
    three wheels; and before the failure the run is the nominal one, bit for bit (the monitor
    changes nothing while it sees nothing)."""
    sc = scenario(tmp_path, {"wheel": wheel, "from_s": 12.0, "kind": kind, **KINDS[kind]})
    tr, fsw = in_process(sc)
    iso = fsw.software.fdir.isolations
    assert [(i.wheel, i.reconfigured) for i in iso] == [(int(wheel[-1]) - 1, True)]
    delay = iso[0].step * 0.1 - 12.0
    assert 0.0 < delay <= DETECTION_S[kind] + 1e-9, delay
    v, m = verdicts(sc, tr)
    assert m["fdir"]["detected"] and m["fdir"]["false_alarms"] == 0
    assert m["fdir"]["detection_s"] == pytest.approx(delay)
    for name in ("peak pointing error, roll", "peak pointing error, pitch", "peak pointing error, yaw",
                 "wheel failure isolated within 2 s", "no false wheel isolation"):
        assert v[name].passed, v[name].line()
    np.testing.assert_array_equal(tr.euler_rad[:121], nominal[0].euler_rad[:121])
    assert fsw.software.wheels_in_use == [i != int(wheel[-1]) - 1 for i in range(4)]


def test_the_nominal_run_isolates_nothing_and_its_residuals_are_round_off(nominal):
    tr, fsw = nominal
    assert fsw.software.fdir.isolations == [] and not fsw.events
    assert max(abs(r) for r in fsw.software.fdir.residual_nms) < 1e-12
    assert np.abs(tr.euler_rad[:, 1]).max() > 1e-3          # the doublet moved it (0.1 deg)


def test_the_fdir_requirements_on_a_run_without_a_failure():
    """Detection needs a failure to detect: not evaluable, so it fails; a false alarm is named."""
    from marsis_sim.sil.requirements import fdir_verdicts
    m = {"fdir": {"failure": None, "isolations": [{"wheel": "rw_2", "t_s": 3.0, "step": 30, "code": "x"}],
                  "detected": None, "detection_s": None, "false_alarms": 1}}
    det, fa = fdir_verdicts({"max_detection_s": 2.0, "no_false_alarm": True}, m)
    assert not det.passed and det.measured is None and "no wheel failure" in det.detail
    assert not fa.passed and fa.measured == 1 and "rw_2 at 3 s" in fa.detail


@pytest.mark.integration
@pytest.mark.parametrize("kind, wheel", [("stuck", "rw_1"), ("no_torque", "rw_2"), ("friction", "rw_3")])
def test_through_ros_the_same_isolation_and_the_same_numbers(tmp_path, installed_kernel, kind, wheel):
    """The scenario through the nodes: the flight software's node isolates the same wheel at
    the same step (its Event on /marsis/events, recorded; its status marks the wheel out of
    use), and every attitude and wheel momentum is the in-process run's, bit for bit."""
    from marsis_sim.bag.reader import decoded
    from marsis_sim.launch import run_scenario
    sc = scenario(tmp_path, {"wheel": wheel, "from_s": 12.0, "kind": kind, **KINDS[kind]}, f"fdir_{kind}")
    res = run_scenario(sc, quiet=True)
    assert res.code == 0, res.message
    m = decoded(res.bag_dir, topics=["/marsis/attitude", "/marsis/wheels", "/marsis/events", "/marsis/adcs/status"])
    tr, fsw = in_process(sc)
    np.testing.assert_array_equal([[a.roll_rad, a.pitch_rad, a.yaw_rad] for a in m["/marsis/attitude"]], tr.euler_rad)
    np.testing.assert_array_equal([list(w.momentum_nms) for w in m["/marsis/wheels"]], tr.wheel_momentum_nms)
    ev = [(e.step, e.source, e.code) for e in m["/marsis/events"] if e.source == "adcs"]
    assert ev == [(i.step, "adcs", "fdir_wheel_isolated") for i in fsw.software.fdir.isolations]
    st = {s.step: s for s in m["/marsis/adcs/status"]}
    k = fsw.software.fdir.isolations[0].step
    j = int(wheel[-1]) - 1
    assert list(st[k - 1].wheel_in_use) == [True] * 4 and not st[k].wheel_in_use[j]
    assert abs(st[k].wheel_residual_nms[j]) > 0.01


BLINDED = ROOT / "ros_ws/scenarios/flown_blinded_tracker.yaml"


def blinded(tmp_path, **over):
    from helpers.inprocess import shipped_scenario
    d = yaml.safe_load(BLINDED.read_text())
    nodes = d["nodes"]
    nodes["adcs"]["params"].append("fdir.yaml")
    if over:
        nodes["adcs"]["overrides"] = over
    return shipped_scenario("flown_blinded_tracker", tmp_path / "bags", nodes=nodes)


def blinded_in_process(sc):
    from helpers.inprocess import run_scenario_in_process
    return run_scenario_in_process(sc)[0]


def test_a_blinded_tracker_is_dropped_and_taken_back_and_a_lost_attitude_is_safe_mode(tmp_path, installed_kernel):
    """flown_blinded_tracker with fdir.yaml: str_a blinded at 120 s is dropped 2 s after its last
    valid measurement (navigating on str_b), str_b at 240 s leaves the gyros alone, and each is
    taken back at its first valid measurement after its blinding; nothing else (the estimate's
    1-sigma, 2.7e-5 rad at most, stays under its 1e-3 bound). With the bound at 1.5e-5 the two
    minutes on the gyros trip it after its 60 s (the estimate too uncertain: safe mode, here
    none to go to, which is said)."""
    tr = blinded_in_process(blinded(tmp_path))
    ev = [(round(e["t_s"], 1), e["code"], e["text"].split(":")[0]) for e in tr.events]
    assert ev == [(121.5, "fdir_tracker_lost", "star tracker str_a dropped"),
                  (241.5, "fdir_tracker_lost", "star tracker str_b dropped"),
                  (360.3, "fdir_tracker_recovered", "star tracker str_b taken back"),
                  (480.3, "fdir_tracker_recovered", "star tracker str_a taken back")]
    assert "no tracker left: the attitude on the gyros alone" in tr.events[1]["text"]
    tr = blinded_in_process(blinded(tmp_path, fdir={"estimate": {"max_sigma_rad": 1.5e-5}}))
    codes = [(round(e["t_s"], 1), e["code"]) for e in tr.events]
    assert codes[2:4] == [(318.0, "fdir_estimate_uncertain"), (318.0, "safe_mode_unavailable")], codes


@pytest.mark.integration
def test_the_tracker_fdir_through_ros(tmp_path, installed_kernel):
    """Its first 130 s through the nodes: str_a dropped at the same step."""
    from marsis_sim.bag.reader import decoded
    from marsis_sim.launch import run_scenario
    sc = blinded(tmp_path)
    sc.duration_s = 130.0
    res = run_scenario(sc, quiet=True)
    assert res.code == 0, res.message
    ev = [(e.step, e.code) for e in decoded(res.bag_dir, topics=["/marsis/events"])["/marsis/events"]]
    assert ev == [(1215, "fdir_tracker_lost")]


def test_on_the_flown_sensors_the_residual_is_a_thousandth_of_the_threshold(tmp_path, installed_kernel):
    """fdir_flown_nominal (the doublet on the bus, nothing failing, the flown sensors): the
    residual reads the body rate through the estimate, so its noise is 0.2 kg m^2 times the rate
    estimate's error: under a thousandth of fdir.yaml's 0.01 N m s (measured 5.9e-6 at most),
    and no wheel is isolated."""
    from helpers.inprocess import run_scenario_in_process, shipped_scenario
    res = []
    _, fsw = run_scenario_in_process(shipped_scenario("fdir_flown_nominal", tmp_path / "bags"),
                                     lambda f, out: res.append(list(f.software.fdir.residual_nms)))
    r = np.abs(np.array(res[20:]))
    assert r.max() < 1e-3 * fsw.software.fdir.params.threshold_nms and r.max() > 0.0
    assert fsw.software.fdir.isolations == []


def test_an_fdir_function_disabled_and_enabled_by_telecommand(tmp_path, installed_kernel):
    """The timeline disables the wheels' FDIR at 11 s: rw_2 seizing at 12 s goes unnoticed; it
    is enabled again at 14 s and isolates rw_2 within a second, from the commanded torques the
    seized wheel does not take (each change an event)."""
    from helpers.inprocess import run_scenario_in_process, shipped_scenario
    d = yaml.safe_load(SCENARIO.read_text())
    nodes = d["nodes"]
    nodes["adcs"]["params"] += ["orbit.yaml", "modes.yaml"]
    sc = shipped_scenario("fdir_wheel_failure", tmp_path / "bags", nodes=nodes,
                          faults={"wheel_failure": {"wheel": "rw_2", "from_s": 12.0, "kind": "stuck"}},
                          telecommands=[{"at_s": 11.0, "command": "fdir", "function": "wheels", "enable": False},
                                        {"at_s": 14.0, "command": "fdir", "function": "wheels", "enable": True}])
    tr, fsw = run_scenario_in_process(sc, n_steps=300)
    ev = [(e["step"], e["code"]) for e in tr.events]
    assert ev[:3] == [(110, "fdir_disabled"), (120, "wheel_failure"), (140, "fdir_enabled")], ev
    iso = fsw.software.fdir.isolations
    assert [i.wheel for i in iso] == [1] and 140 < iso[0].step <= 150
