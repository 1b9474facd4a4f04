"""Flexible-vehicle costs for ``make bench``: the 100 s paper scenario in process (no ROS)
with the flexible and the rigid plant side by side, and one vehicle eigen-solution."""
from __future__ import annotations

import sys
import time
from pathlib import Path


def in_process(root: Path, model: str, closed: bool, dt: float = 0.1, repeats: int = 3,
               kernel: str = "c") -> tuple[float, float]:
    """(sim seconds per wall second while stepping, one-off set-up seconds): the best of
    ``repeats`` runs, as timeit reports (a shared machine only ever slows a run down).
    ``kernel``: ``c`` (the compiled flexible step, as the plant node uses it) or ``python``
    (its reference); see ``marsis_sim.physics.vehicle.kernel``."""
    import os
    os.environ["MARSIS_KERNEL"] = kernel
    sys.path.insert(0, str(root / "tests" / "helpers"))
    from inprocess import adcs_controller
    from marsis_sim.analysis.audit import doublet
    from marsis_sim.params import plant_parameters
    from marsis_sim.physics.plant_model import PlantModel
    from marsis_sim.simulate import simulate
    t0 = time.perf_counter()
    p = plant_parameters("predictive", plant={"model": model})
    m = PlantModel(p)
    if model == "flexible" and m.integrator != f"etdrk4-{kernel}":
        raise SystemExit(f"benchmark: the {kernel} step is not available (integrator {m.integrator}; "
                         f"is the compiled step built? see ros_ws/colcon_build.log)")
    m.prepare(dt)
    ctrl = adcs_controller(root / "ros_ws" / "config", dt) if closed else None
    t1 = time.perf_counter()
    best = float("inf")
    for _ in range(repeats):
        m = PlantModel(p)
        m.prepare(dt)
        ts = time.perf_counter()
        simulate(m, dt, int(round(100.0 / dt)), ctrl, doublet())
        best = min(best, time.perf_counter() - ts)
    return 100.0 / best, t1 - t0


def eigen_solution_s() -> float:
    from marsis_sim.physics.vehicle.model import load_vehicle
    from marsis_sim.physics.vehicle.modes import vehicle_modes
    t = time.perf_counter()
    vehicle_modes(load_vehicle("predictive"))      # boom modes, hybrid assembly, every mode labelled
    return time.perf_counter() - t


def main(root: Path) -> dict:
    print("Flexible vehicle:")
    t_eig = eigen_solution_s()
    print(f"  one vehicle eigen-solution (boom modes + hybrid model, all 69 modes labelled): {t_eig:.3f} s")
    res = {"eigen_solution_s": t_eig, "in_process_x_real_time": {}}
    for closed in (False, True):
        cells = []
        for model, kernel in (("flexible", "c"), ("flexible", "python"), ("rigid", "c")):
            rate, setup = in_process(root, model, closed, kernel=kernel)
            label = {"c": "flexible (C step)", "python": "flexible (Python step)"}[kernel] \
                if model == "flexible" else "rigid"
            cells.append(f"{label} {rate:7.1f}x (set-up {setup:.2f} s)")
            res["in_process_x_real_time"][f"{'closed' if closed else 'open'} {label}"] = rate
            if kernel == "c" and model == "flexible":
                verdict = "met" if rate >= 1000 else "NOT met"
        print(f"  100 s scenario in process, 10 Hz, {'closed' if closed else 'open  '} loop: "
              + " | ".join(cells) + f"  [x real time; goal 1000x flexible: {verdict}]")
    return res
