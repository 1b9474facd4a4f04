"""The compiled plant step with its outputs (``_etdrk4.plant_step``, used by
``physics.batch.PlantBatch``) against its Python reference (the same class with
``reference = True``: the array arithmetic of ``physics/batch.py`` around the compiled ETDRK4
step): every output of every step equal, bit for bit, for one case and for batches, one
vehicle or several, through torque and momentum saturation, a stuck, a dead and a rubbing wheel,
disturbances through the wheels and on the bus, and two integration substeps."""
import numpy as np
import pytest

from marsis_sim.physics.batch import PlantBatch
from marsis_sim.physics.plant_model import PlantModel

from conftest import plant_params

FIELDS = ("t_s", "q_mci_to_body", "q_lvlh_to_body", "omega_body_mci_rad_s", "wheel_speed_rad_s",
          "wheel_momentum_nms", "wheel_applied_torque_nm", "wheel_torque_saturated", "wheel_momentum_saturated",
          "modal_coordinates", "modal_rates", "lvlh_rate_rad_s", "euler_rad", "omega_body_lvlh_rad_s",
          "wheel_momentum_body_nms", "boom_tip_deflection_body_m", "lvlh_accel_rad_s2")
ORBIT = ("r_mci_m", "v_mci_m_s", "true_anomaly_rad", "radius_m", "lvlh_rate_rad_s", "lvlh_accel_rad_s2",
         "q_mci_to_lvlh")
PLANTS = {
    "nominal": {},
    "tumbling, spinning wheels": {"plant": {"initial": {"euler_lvlh_to_body_deg": [10.0, -20.0, 30.0],
                                                        "omega_body_lvlh_rad_s": [0.01, -0.02, 0.005],
                                                        "wheel_speed_rad_s": [300.0, -200.0, 100.0]}}},
    "stuck yaw wheel": {"plant": {"wheel_failure": {"wheel": "yaw", "from_s": 0.3, "kind": "stuck"}}},
    "dead roll wheel": {"plant": {"wheel_failure": {"wheel": "roll", "from_s": 0.0, "kind": "no_torque"}}},
    "damped 5 %": {"vehicle": {"damping_ratio": 0.05}},
    "pitch bearing friction": {"plant": {"initial": {"wheel_speed_rad_s": [0.0, 0.0, 40.0]},
                                         "wheel_failure": {"wheel": "pitch", "from_s": 0.25, "kind": "friction",
                                                           "growth_nm_per_s": 3.0}}},
    "two substeps": {"plant": {"substeps": 2}},
}


def run(names, reference: bool, steps: int = 40):
    models = [PlantModel(plant_params(**PLANTS[n])) for n in names]
    pb = PlantBatch(models)
    pb.reference = reference
    pb.prepare(0.1)
    rng = np.random.default_rng(11)
    rec = [pb.outputs()]
    for k in range(steps):
        U = rng.normal(0.0, 0.6, (len(models), 3))           # past the 1 N m limit at times
        DW = rng.normal(0.0, 0.05, (len(models), 3)) if k % 2 else None
        DE = rng.normal(0.0, 0.05, (len(models), 3)) if k % 3 else None
        pb.step(0.1, U, DW, DE)
        rec.append(pb.outputs())
    return rec


def assert_same(ref, got):
    for k, (a, b) in enumerate(zip(ref, got)):
        for f in FIELDS:
            x, y = np.asarray(getattr(a, f)), np.asarray(getattr(b, f))
            assert x.shape == y.shape and x.dtype == y.dtype and x.tobytes() == y.tobytes(), (k, f)
        for i in range(len(a.t_s)):
            for f in ORBIT:
                assert np.asarray(getattr(a.orbits[i], f)).tobytes() == np.asarray(getattr(b.orbit(i), f)).tobytes()
            ca, cb = a.case(i), b.case(i)
            assert ca.euler_rad == cb.euler_rad and ca.orbit.lvlh_rate_rad_s == cb.orbit.lvlh_rate_rad_s


@pytest.mark.integration
@pytest.mark.parametrize("names", [["nominal"], ["nominal"] * 6, list(PLANTS)[:5], ["two substeps"] * 2,
                                   ["tumbling, spinning wheels"], ["pitch bearing friction"] * 2],
                         ids=["one", "six of one vehicle", "five plants", "substeps", "tumbling", "friction"])
def test_the_compiled_plant_step_equals_its_reference_to_the_bit(installed_kernel, names):
    if installed_kernel is None:
        pytest.skip("no ros_ws/install: nothing compiled")
    ref, got = run(names, True), run(names, False)
    from marsis_sim.physics.vehicle.kernel import CompiledPlant
    pb = PlantBatch([PlantModel(plant_params(**PLANTS[n])) for n in names])
    assert isinstance(pb._compiled(0.1), CompiledPlant)             # the path under test is the compiled one
    assert_same(ref, got)
    if len(names) == 5:               # the stress reached every limit and both failures
        sat = np.array([o.wheel_torque_saturated for o in ref])
        msat = np.array([o.wheel_momentum_saturated for o in ref])
        applied = np.array([o.wheel_applied_torque_nm for o in ref])
        assert sat.any() and msat.any()
        assert np.all(applied[1:, 3, 0] == 0.0)                    # the dead roll wheel
        speed = np.array([o.wheel_speed_rad_s for o in ref])
        assert np.abs(speed[:4, 2, 1]).max() > 0.05                # the yaw wheel spins, then sticks:
        assert np.abs(speed[5:, 2, 1]).max() < 1e-3 * np.abs(speed[:4, 2, 1]).max()


@pytest.mark.integration
def test_bad_buffers_are_one_clear_error(installed_kernel):
    if installed_kernel is None:
        pytest.skip("no ros_ws/install: nothing compiled")
    pb = PlantBatch([PlantModel(plant_params())])
    cp = pb._compiled(0.1)
    with pytest.raises(ValueError, match="U must be float64 with 3 values"):
        cp.step(pb.X, pb.t, np.zeros(4))
    with pytest.raises(ValueError, match="X must be float64"):
        cp.step(pb.X[:, :-1].copy(), pb.t, np.zeros(3))
