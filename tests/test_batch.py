"""A batch of cases stepped together (``marsis_sim.simulate.simulate_batch``: a campaign's
in-process tier) against each case stepped alone (``simulate``: a batch of one, the arithmetic
the plant node and the fault node run): every recorded number equal, bit for bit, whatever the
case's neighbours, with the compiled step (shared matrices in blocks of four, or one set per
case) and with the Python step. Faults (sensor noise and bias, command delay, drops, a
corrupted command), the command gate's policies and different disturbances in one batch."""
import sys

import numpy as np
import pytest

from marsis_sim.command_gate import CommandGate
from marsis_sim.loop_params import LoopParams
from marsis_sim.physics.disturbance import TorqueProfile
from marsis_sim.physics.plant_model import PlantModel
from marsis_sim.simulate import simulate, simulate_batch
from marsis_sim.sil.faults import FaultInjector, FaultPlan

from conftest import CONFIG, ROOT, adcs_params, plant_params

sys.path.insert(0, str(ROOT / "tests" / "helpers"))

DT, STEPS = 0.1, 160
FIELDS = ("t_s", "euler_rad", "omega_body_mci_rad_s", "wheel_speed_rad_s", "wheel_momentum_nms",
          "tip_deflection_body_m", "modal_coordinates", "disturbance_nm", "wheel_torque_saturated",
          "wheel_momentum_saturated")


def profile(start_s=2.0, amplitude_nm=0.33, kind="doublet", **extra):
    return TorqueProfile.from_dict({"profile": {"kind": kind, "axis_body": [0.0, 0.0, 1.0], "amplitude_nm": amplitude_nm,
                                                "start_s": start_s, "pulse_s": 3.0, **extra}})


CASES = [   # (plant overrides, disturbance, faults, kp scale, invalid-command policy)
    ({}, profile(), None, 1.0, "zero"),
    ({}, profile(start_s=3.5, amplitude_nm=0.2), {"seed": 3, "sensor": {"attitude_noise_rad": 2e-6,
                                                                        "rate_bias_rad_s": [0.0, 0.0, 1e-7]}}, 1.1, "zero"),
    ({}, profile(start_s=1.0), {"seed": 4, "command_delay_steps": 2, "command_drop": {"probability": 0.2}}, 0.9, "hold"),
    ({}, profile(kind="piecewise", levels=[1.0, -0.5, 0.25, -0.75]),
     {"seed": 5, "command_corrupt": {"steps": [30], "value": "nan", "wheel": 1}}, 1.0, "hold"),
    ({}, profile(kind="sine", frequency_hz=0.07, cycles=2.0), {"seed": 6, "sensor": {"rate_noise_rad_s": 1e-7}},
     1.05, "zero"),
    ({}, None, None, 1.0, "zero"),
]


def build(case, plant_over):
    over, dist, faults, kp, policy = case
    p = plant_params(**{**plant_over, **over})
    p = {**p, "loop": {**p.get("loop", {}), "invalid_command": policy}}
    model = PlantModel(p)
    inj = FaultInjector(FaultPlan.from_dict(faults)) if faults else None
    gate = CommandGate.from_loop(LoopParams.from_dict(p), model.n_wheels, model.wheels.max_torque_nm)
    a = adcs_params()
    a["gains"] = {ax: {k: v * kp if k == "kp_nm_per_rad" else v for k, v in g.items()}
                  for ax, g in a["gains"].items()}
    return model, dist, inj, gate, a


def alone(case, plant_over):
    from marsis_adcs.inprocess import controller
    model, dist, inj, gate, a = build(case, plant_over)
    return simulate(model, DT, STEPS, controller(a, DT), dist, inj, gate)


def together(cases, plant_over):
    from marsis_adcs.inprocess import controller
    built = [build(c, po) for c, po in zip(cases, plant_over)]
    step = controller.batch([b[4] for b in built], DT)
    return simulate_batch([b[0] for b in built], DT, STEPS, step, [b[1] for b in built], [b[2] for b in built],
                          [b[3] for b in built])


def same(tr, ref, label):
    for f in FIELDS:
        np.testing.assert_array_equal(getattr(tr, f), getattr(ref, f), err_msg=f"{label}: {f}")
    assert tr.events == ref.events, label
    assert tr.stopped == ref.stopped, label


def check(plant_over):
    trs = together(CASES, plant_over)
    for i, (case, po, tr) in enumerate(zip(CASES, plant_over, trs)):
        same(tr, alone(case, po), f"case {i}")
    return trs


@pytest.mark.integration
def test_a_batch_of_one_plant_steps_each_case_as_alone_compiled(installed_kernel, monkeypatch):
    """Six cases of one vehicle (the compiled step's shared matrices: a block of four, then
    two), each with its own faults, gains, gate policy and disturbance."""
    if installed_kernel is None:
        pytest.skip("no ros_ws/install: nothing compiled")
    from marsis_sim.physics import batch
    seen = []
    orig = batch.PlantBatch._compiled

    def spy(self, dt):
        cp = orig(self, dt)
        seen.append(None if cp is None else cp.shared)
        return cp
    monkeypatch.setattr(batch.PlantBatch, "_compiled", spy)
    trs = check([{}] * len(CASES))
    assert seen and seen[0] is True                       # one set of matrices for the six
    events = {e["code"] for tr in trs for e in tr.events}
    assert {"fault_delay", "fault_drop", "fault_corrupt", "invalid_command"} <= events
    pitch = np.array([np.abs(tr.euler_rad[:, 1]).max() for tr in trs])
    assert len(set(pitch.round(12))) == len(CASES)        # six different runs, not one six times


@pytest.mark.integration
def test_a_batch_of_different_plants_steps_each_case_as_alone_compiled(installed_kernel):
    """The same cases on three vehicles (damping and a root spring differ): one set of
    matrices per case."""
    if installed_kernel is None:
        pytest.skip("no ros_ws/install: nothing compiled")
    overs = [{}, {"vehicle": {"damping_ratio": 0.05}}, {}, {"vehicle": {"damping_ratio": 0.01}}, {}, {}]
    check(overs)


def test_a_batch_steps_each_case_as_alone_with_the_python_step(monkeypatch):
    """Without the compiled module (the library tests import src/): the same equality."""
    monkeypatch.setenv("MARSIS_KERNEL", "python")
    check([{}] * len(CASES))


def test_tip_deflection_sums_the_modes_in_order_to_the_bit():
    """Both ways equal adding the modes one by one (the order a batch of any size and the plant
    node share): the running sum (up to 64 cases) and the loop (more), up to 120 modes."""
    import numpy as np
    from marsis_sim.physics.batch import tip_deflection
    rng = np.random.default_rng(17)
    for shape in [(), (1,), (4,), (64,), (3, 5), (65,), (256,)]:
        for nm in (1, 2, 7, 60, 120):
            T = rng.normal(size=(9, nm))
            eta = rng.normal(size=shape + (nm,)) * 10.0 ** rng.uniform(-5, 5, size=shape + (nm,))
            ref = T[:, 0] * eta[..., 0, None]
            for k in range(1, nm):
                ref = ref + T[:, k] * eta[..., k, None]
            assert np.array_equal(tip_deflection(T, eta), ref), (shape, nm)
