"""Step-size convergence of the flexible plant (README table): the paper's closed-loop
scenario in process with 1..8 integration steps per 0.1 s control period, against 32, and the
torque-free tumbling vehicle's momentum and energy drift per step size.

    python -m benchmarks.convergence
"""
from __future__ import annotations

import sys

import numpy as np

from benchmarks import ROOT, use_installed_packages

use_installed_packages()
sys.path[:0] = [str(ROOT / "tests" / "helpers"), str(ROOT / "tests")]


def main() -> dict:
    from inprocess import adcs_controller
    from marsis_sim.analysis.audit import doublet
    from marsis_sim.params import plant_parameters
    from marsis_sim.physics.frames import axis_angle
    from marsis_sim.physics.plant_model import PlantModel
    from marsis_sim.simulate import simulate
    from marsis_sim.physics.vehicle.dynamics import FlexibleSpacecraft
    from conftest import vehicle

    def run(sub):
        m = PlantModel(plant_parameters("predictive", plant={"substeps": sub}))
        return simulate(m, 0.1, 1000, adcs_controller(ROOT / "ros_ws/config", 0.1), doublet())
    ref = run(32)
    res = {"closed_loop": [], "tumble": []}
    print("Closed-loop paper scenario (2 %), 0.1 s control period, max |difference| to 32 steps per period:")
    print(f"  {'steps/period':>12} {'h [s]':>8} {'pitch [rad]':>12} {'wheel [N m s]':>14} {'dipole tip [m]':>15}")
    for sub in (1, 2, 4, 8):
        tr = run(sub)
        res["closed_loop"].append({"steps_per_period": sub, "h_s": 0.1 / sub,
                                   "pitch_rad": float(np.abs(tr.euler_rad[:, 1] - ref.euler_rad[:, 1]).max()),
                                   "wheel_nms": float(np.abs(tr.wheel_momentum_nms[:, 2] - ref.wheel_momentum_nms[:, 2]).max()),
                                   "tip_m": float(np.abs(tr.tip_deflection_body_m - ref.tip_deflection_body_m).max())})
        print(f"  {sub:>12} {0.1 / sub:>8.4f} {np.abs(tr.euler_rad[:, 1] - ref.euler_rad[:, 1]).max():>12.2e} "
              f"{np.abs(tr.wheel_momentum_nms[:, 2] - ref.wheel_momentum_nms[:, 2]).max():>14.2e} "
              f"{np.abs(tr.tip_deflection_body_m - ref.tip_deflection_body_m).max():>15.2e}")
    print(f"  (peaks: pitch {np.abs(ref.euler_rad[:, 1]).max():.3e} rad, wheel "
          f"{np.abs(ref.wheel_momentum_nms[:, 2]).max():.3f} N m s, tip {np.abs(ref.tip_deflection_body_m).max():.3e} m)")
    sc = FlexibleSpacecraft(vehicle(damping_ratio=0.0))
    eta = np.zeros(sc.n)
    for b in sc.vehicle.blocks:
        eta[b.index.start:b.index.start + 4] = [0.3, -0.2, 0.05, 0.02]
    x0 = sc.initial_state(axis_angle([1, 2, 3], 0.4), [0.02, -0.03, 0.04], [30.0, -12.0, 45.0], eta)
    H0, E0 = sc.angular_momentum_mci(x0), sc.energy(x0)
    print("Torque-free tumbling (0.05 rad/s) with vibrating booms, 100 s, no damping, relative drift:")
    print(f"  {'h [s]':>8} {'momentum':>10} {'energy':>10}")
    for h in (0.1, 0.05, 0.02, 0.01):
        x = x0
        for k in range(int(round(100 / h))):
            x = sc.step(x, k * h, h, np.zeros(3), lambda t, q: np.zeros(3))
        res["tumble"].append({"h_s": h, "momentum": float(np.linalg.norm(sc.angular_momentum_mci(x) - H0)
                                                           / np.linalg.norm(H0)),
                              "energy": float(abs(sc.energy(x) - E0) / E0)})
        print(f"  {h:>8.3f} {np.linalg.norm(sc.angular_momentum_mci(x) - H0) / np.linalg.norm(H0):>10.1e} "
              f"{abs(sc.energy(x) - E0) / E0:>10.1e}")
    lam = sc.vehicle.omega_rad_s.max()
    print(f"  (highest boom mode kept: {lam / 2 / np.pi:.1f} Hz; classical RK4 is stable only for "
          f"h < 2.785 / omega = {2.785 / lam * 1e3:.2f} ms)")
    res["peaks"] = {"pitch_rad": float(np.abs(ref.euler_rad[:, 1]).max()),
                    "wheel_nms": float(np.abs(ref.wheel_momentum_nms[:, 2]).max()),
                    "tip_m": float(np.abs(ref.tip_deflection_body_m).max())}
    res["highest_mode_hz"] = float(lam / 2 / np.pi)
    return res


if __name__ == "__main__":
    main()
