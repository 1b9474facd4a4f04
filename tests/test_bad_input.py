"""Bad input gets a clear error that names the field and the allowed range."""
import pytest

from marsis_sim.params import ParameterError, load_yaml, node_parameters
from marsis_sim.physics.plant_model import PlantModel

from conftest import CONFIG, marsis_cli, plant_params


def test_malformed_yaml_names_the_file(tmp_path):
    f = tmp_path / "bad.yaml"
    f.write_text("plant:\n  ros__parameters: {duration_s: [1, 2\n")
    with pytest.raises(ParameterError, match=r"malformed YAML in .*bad.yaml"):
        load_yaml(f)
    with pytest.raises(ParameterError, match="cannot read parameter file"):
        load_yaml(tmp_path / "missing.yaml")
    from marsis_sim.launch import Scenario       # a mistyped scenario path is told as one
    with pytest.raises(ParameterError, match=r"cannot read scenario file .*missing.yaml: No such file"):
        Scenario.load(tmp_path / "missing.yaml")
    f.write_text("plant: {not_ros_parameters: 1}\n")
    with pytest.raises(ParameterError, match="section 'plant' must hold 'ros__parameters'"):
        node_parameters(f, "plant")


def test_a_parsed_file_is_each_reader_own_copy(tmp_path):
    """Files are parsed once; each read gets its own copy (a reader that changes it changes
    nothing another reader sees), equal to a deep copy, dates and nested lists included."""
    import copy
    f = tmp_path / "p.yaml"
    f.write_text("a: {b: [1, 2.5, {c: x}], d: 2026-12-19, e: null, f: true}\n")
    first = load_yaml(f)
    assert first == copy.deepcopy(first) and first["a"]["d"].year == 2026
    first["a"]["b"][2]["c"] = "changed"
    first["a"]["b"].append(3)
    assert load_yaml(f) == {"a": {"b": [1, 2.5, {"c": "x"}], "d": first["a"]["d"], "e": None, "f": True}}


def test_missing_and_out_of_range_plant_parameters():
    p = plant_params()
    del p["orbit"]["mu_m3_s2"]
    with pytest.raises(ParameterError, match="missing parameter 'orbit.mu_m3_s2'"):
        PlantModel(p)
    p = plant_params()
    p["wheels"]["spin_inertia_kgm2"] = -0.2
    with pytest.raises(ParameterError, match=r"'wheels.spin_inertia_kgm2' = -0.2 is outside the allowed range"):
        PlantModel(p)
    p = plant_params(plant={"model": "rigid"})
    p["spacecraft"]["inertia_kgm2"] = [1, 0, 0, 0, 1, 0, 0, 0, 5.0]
    with pytest.raises(ParameterError, match="triangle inequality"):
        PlantModel(p)
    p = plant_params()
    p["vehicle"]["bus"]["inertia_kgm2"] = [1, 0, 0, 0, 1, 0, 0, 0, 5.0]
    with pytest.raises(ParameterError, match="'vehicle.bus.inertia_kgm2' must be positive definite"):
        PlantModel(p)
    p = plant_params()
    p["plant"]["model"] = "flexibel"
    with pytest.raises(ParameterError, match=r"'plant.model' = 'flexibel': allowed \('flexible', 'rigid'\)"):
        PlantModel(p)
    p = plant_params()
    p["vehicle"]["booms"]["monopole"]["z_axis_body"] = [0.0, 1.0, 0.0]
    with pytest.raises(ParameterError, match="'vehicle.booms.monopole.axis_body' and "
                                             "'vehicle.booms.monopole.z_axis_body' must be orthogonal"):
        PlantModel(p)
    p = plant_params()
    p["vehicle"]["damping_ratio"] = 1.5
    with pytest.raises(ParameterError, match=r"'vehicle.damping_ratio' = 1.5 is outside the allowed range"):
        PlantModel(p)
    p = plant_params()
    p["wheels"]["axes_body"] = [1, 0, 0, 0, 1, 0, 0.6, 0.8, 0.0]
    with pytest.raises(ParameterError, match="span 3-D space"):
        PlantModel(p)
    p = plant_params()
    p["orbit"]["mu_m3_s2"] = "4.28e13"          # YAML 1.1 reads this as a string
    with pytest.raises(ParameterError, match="'orbit.mu_m3_s2' must be a number"):
        PlantModel(p)


@pytest.mark.integration
def test_a_plant_missing_a_parameter_fails_pre_flight_with_its_name(tmp_path):
    """Found by the plant's own validators before any process starts (issue #7)."""
    import yaml
    from marsis_sim.launch import Scenario
    from marsis_sim.params import ParameterError
    bad = yaml.safe_load((CONFIG / "orbit.yaml").read_text())
    del bad["/**"]["ros__parameters"]["orbit"]["mu_m3_s2"]
    cfg = tmp_path / "config"
    cfg.mkdir()
    for f in CONFIG.glob("*.yaml"):
        (cfg / f.name).write_text(f.read_text())
    (cfg / "orbit.yaml").write_text(yaml.safe_dump(bad))
    sc = {"name": "bad", "duration_s": 1.0, "step_s": 0.01, "params_dir": str(cfg),
          "nodes": {"plant": {"params": ["timing.yaml", "spacecraft.yaml", "orbit.yaml", "plant.yaml",
                                         "booms_calibrated.yaml", "vehicle.yaml"]}}}
    f = tmp_path / "bad.yaml"
    f.write_text(yaml.safe_dump(sc))
    with pytest.raises(ParameterError, match=r"node 'plant': missing parameter 'orbit.mu_m3_s2'"):
        Scenario.load(f, tmp_path / "bags")
    assert not (tmp_path / "bags").exists()


def scenario_text(tmp_path, **edits):
    import yaml
    from conftest import SCENARIOS
    d = yaml.safe_load((SCENARIOS / "paper_closed_loop_flex_2pct.yaml").read_text())
    d["params_dir"] = str(CONFIG)
    d.update(edits)
    return yaml.safe_dump(d, sort_keys=False)


@pytest.mark.parametrize("name", ["../../escape_test", "/tmp/abs", "a/b", "..", ".", "tab\there", "new\nline",
                                  "back\\slash"])
def test_a_run_name_is_a_plain_file_name(tmp_path, name):
    """Was: `name: ../../escape_test` wrote its bag two levels above --out."""
    from marsis_sim.launch import Scenario
    f = tmp_path / "s.yaml"
    f.write_text(scenario_text(tmp_path, name=name))
    with pytest.raises(ParameterError, match=r"s.yaml:1: 'name' = .*: allowed a plain file name \(no '/', "):
        Scenario.load(f, tmp_path / "out")
    assert not (tmp_path / "out").exists() and not (tmp_path.parent / "escape_test").exists()


def test_numbers_are_read_as_people_write_them(tmp_path):
    """YAML 1.1 reads 1e9 as a string: was "must be a number, got '1e9'"; now it is the
    number, and out of the allowed range."""
    from marsis_sim.launch import Scenario
    f = tmp_path / "s.yaml"
    f.write_text(scenario_text(tmp_path).replace("duration_s: 100.0", "duration_s: 1e9"))
    with pytest.raises(ParameterError, match=r"'duration_s' = 1000000000.0 is outside the allowed range \[0.0, "
                                             r"10000000.0\]"):
        Scenario.load(f, tmp_path / "out")
    f.write_text(scenario_text(tmp_path).replace("duration_s: 100.0", "duration_s: 1e2"))
    assert Scenario.load(f, tmp_path / "out").duration_s == 100.0
    from marsis_sim.params import parse_yaml
    assert parse_yaml("a: 1e9\nb: -2.5E-3\nc: 10\nd: 1.0\ne: 1e\nf: 0x10\n") == \
        {"a": 1e9, "b": -2.5e-3, "c": 10, "d": 1.0, "e": "1e", "f": 16}


@pytest.mark.parametrize("text, message", [
    ("", r"the scenario file is empty \(a mapping of keys was expected\)"),
    ("# only a comment\n", "the scenario file is empty"),
    ("- a\n- b\n", "top level must be a mapping of keys, got a list"),
])
def test_an_empty_or_listed_scenario_is_said_in_words(tmp_path, text, message):
    """Was: "got NoneType"."""
    from marsis_sim.launch import Scenario
    f = tmp_path / "s.yaml"
    f.write_text(text)
    with pytest.raises(ParameterError, match=message):
        Scenario.load(f)


def test_info_of_a_bag_with_no_message_shows_no_date_and_export_writes_exact_times(tmp_path):
    """Was: a bag stopped before step 0 showed 1970; CSV times 0.10000000000000142."""
    from marsis_sim.bag.dataset import open_bag
    from marsis_sim.bag.export import export_csv
    from marsis_sim.bag.info import info_text
    from marsis_sim.bag.writer import BagWriter
    w = BagWriter(tmp_path / "empty")
    w.add_topic("/clock", "rosgraph_msgs/msg/Clock", [])
    w.close()
    text = info_text(open_bag(tmp_path / "empty"))
    assert "Start:             - (no messages)" in text and "1970" not in text
    import struct
    w = BagWriter(tmp_path / "clk")
    w.add_topic("/clock", "rosgraph_msgs/msg/Clock", [])
    epoch = 1_119_225_600_000_000_000
    for k in range(40):
        ns = epoch + k * 100_000_000
        w.write("/clock", b"\x00\x01\x00\x00" + struct.pack("<iI", *divmod(ns, 1_000_000_000)), ns)
    w.close()
    f = export_csv(open_bag(tmp_path / "clk"), tmp_path / "csv")[0]
    times = [ln.split(",")[1] for ln in f.read_text().splitlines()[1:]]
    assert times[:4] == ["0.0", "0.1", "0.2", "0.3"] and times[37] == "3.7"


@pytest.mark.parametrize("argv, words", [
    (["launch", "paper_closd_loop_flex_2pct"], "did you mean 'paper_closed_loop_flex_2pct'?"),
    (["check", "predictiv_open_loop_flex_2pct"], "did you mean 'predictive_open_loop_flex_2pct'?"),
    (["campaign", "run", "paper_closed_lop", "--cases", "4"], "did you mean 'paper_closed_loop'?"),
    (["campaign", "worst", "worst_disturbanc", "--metric", "axes.pitch.peak_error_deg"],
     "did you mean 'worst_disturbance'?"),
])
def test_a_misspelled_shipped_name_is_one_line_with_the_closest(tmp_path, argv, words):
    """A scenario or spec named as the shipped ones are, with a typo: one line naming the closest
    shipped one and listing them, exit 2, from any directory, nothing written."""
    r = marsis_cli(*argv, cwd=tmp_path)
    assert r.returncode == 2, r.stdout + r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and words in lines[0] and "shipped:" in lines[0], r.stderr
    assert list(tmp_path.iterdir()) == []
