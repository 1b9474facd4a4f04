"""Bad input gets a clear error that names the field and the allowed range."""
import pytest

from marsis_sim.params import ParameterError, load_yaml, node_parameters
from marsis_sim.physics.plant_model import PlantModel

from conftest import CONFIG, plant_params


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
