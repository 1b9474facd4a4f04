"""The shipped flight software as an in-process controller for `marsis_sim.physics.simulate`
(tests and benchmarks only: the simulator package itself never imports marsis_adcs)."""
from __future__ import annotations

from marsis_adcs.allocation import WheelConfig, allocate
from marsis_adcs.config import load_params_files
from marsis_adcs.control_law import NadirHoldLaw


def adcs_controller(config_dir, dt: float):
    """``controller(outputs) -> motor torques`` as the ADCS node computes them."""
    p = load_params_files([config_dir / "spacecraft.yaml", config_dir / "adcs.yaml"])
    law = NadirHoldLaw.from_dict(p)
    wheels = WheelConfig.from_dict(p)

    def controller(out):
        o = law.compute(out.q_lvlh_to_body, out.omega_body_mci_rad_s, out.orbit.lvlh_rate_rad_s,
                        out.orbit.lvlh_accel_rad_s2)
        return allocate(wheels, o.torque_body_nm, out.wheel_momentum_nms, dt).motor_torque_nm
    return controller
