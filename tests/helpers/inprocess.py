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
