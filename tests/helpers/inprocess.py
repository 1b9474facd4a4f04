"""The shipped flight software as an in-process controller for `marsis_sim.simulate`
(tests and benchmarks only: the simulator package itself never imports marsis_adcs), from the
parameter files of ``config_dir`` (the ADCS's own factory, ``marsis_adcs.inprocess``)."""
from __future__ import annotations

from marsis_adcs.config import load_params_files
from marsis_adcs.inprocess import controller


def adcs_controller(config_dir, dt: float, vehicle_set: str | None = "predictive"):
    """``controller(outputs) -> motor torques`` as the ADCS node computes them, with the
    flight software's model of the ``vehicle_set`` vehicle (its feed-forward inertia, as a
    scenario of that set gives it; None: spacecraft.yaml's rigid bus, as the rigid scenario)."""
    files = [config_dir / "spacecraft.yaml"]
    if vehicle_set is not None:
        files.append(config_dir / f"adcs_inertia_{vehicle_set}.yaml")
    return controller(load_params_files([*files, config_dir / "adcs.yaml"]), dt)


def shipped_scenario(shipped: str, out_dir, **change):
    """A shipped scenario (``ros_ws/scenarios/SHIPPED.yaml``) with the tree's parameter files and
    some of its keys changed (``change``, its ``name`` too), checked as the launcher checks it."""
    import yaml
    from conftest import CONFIG, ROOT
    from marsis_sim.launch import Scenario
    path = ROOT / "ros_ws" / "scenarios" / f"{shipped}.yaml"
    d = yaml.safe_load(path.read_text())
    d.update(params_dir=str(CONFIG), **change)
    return Scenario.from_dict(d, path, out_dir)


def run_scenario_in_process(sc, on_step=None, n_steps: int | None = None):
    """A scenario in process, as a campaign case runs it: its plant, its disturbance, the flight
    software with what the launcher adds to its parameters and, with ``sensors: flown``, the
    sensors (marsis_sim.sensors.loop) and the flight software's flown form. ``on_step(fsw,
    out)`` after each step's command. Returns ``(trajectory, the flight software's step)``; the
    software's events are among the trajectory's."""
    from marsis_sim.physics.disturbance import TorqueProfile
    from marsis_sim.physics.plant_model import PlantModel
    from marsis_sim.scenario.derived import flight_software_parameters, plant_parameters
    from marsis_sim.simulate import simulate
    p = flight_software_parameters(sc)
    if sc.sensors == "flown":
        from marsis_sim.sensors.loop import FlownSensing
        sp = sc.merged["sensors"]
        sensing = FlownSensing(sp, sc.step_s, sp["orbit"]["mars_radius_m"], sc.epoch_ns())
        fsw = controller.flown(p, sc.step_s)
        read = sensing.inputs
    else:
        fsw, read = controller(p, sc.step_s), (lambda out: out)

    def ctrl(out):
        u = fsw(read(out))
        if on_step is not None:
            on_step(fsw, out)
        return u
    ctrl.events = fsw.events
    prof = TorqueProfile.from_dict(sc.merged["disturbance"]) if "disturbance" in sc.merged else None
    n = int(round(sc.duration_s / sc.step_s)) if n_steps is None else n_steps
    return simulate(PlantModel(plant_parameters(sc)), sc.step_s, n, ctrl, prof), fsw
