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


def batch_rate(root: Path, B: int = 64, dt: float = 0.1, repeats: int = 2) -> float:
    """The 100 s doublet, closed loop, for ``B`` cases of one vehicle stepped together (the
    campaigns' arrays, the flight software's batch law): simulated seconds per wall second
    per case (the best of ``repeats``)."""
    import os
    os.environ["MARSIS_KERNEL"] = "c"
    from marsis_adcs.config import load_params_files
    from marsis_adcs.inprocess import controller
    from marsis_sim.analysis.audit import doublet
    from marsis_sim.params import plant_parameters
    from marsis_sim.physics.plant_model import PlantModel
    from marsis_sim.simulate import simulate_batch
    cfg = root / "ros_ws" / "config"
    a = load_params_files([cfg / "spacecraft.yaml", cfg / "adcs_inertia_predictive.yaml", cfg / "adcs.yaml"])
    p = plant_parameters("predictive")
    best = float("inf")
    for _ in range(repeats):
        models = [PlantModel(p) for _ in range(B)]
        for m in models:
            m.prepare(dt)
        step = controller.batch([a] * B, dt)
        t = time.perf_counter()
        simulate_batch(models, dt, int(round(100.0 / dt)), step, [doublet()] * B)
        best = min(best, time.perf_counter() - t)
    return B * 100.0 / best


def plant_step_us(B: int, dt: float = 0.1, steps: int = 1000, repeats: int = 3, shared: bool = True) -> float:
    """The plant's step with its outputs (``PlantBatch.step`` then ``outputs``: what the loop
    asks of the plant per control period) [us per case and step], the compiled path; ``shared``:
    one vehicle for the ``B`` cases, else each its own (a campaign's dispersed vehicles)."""
    import os
    import numpy as np
    os.environ["MARSIS_KERNEL"] = "c"
    from marsis_sim.params import plant_parameters
    from marsis_sim.physics.batch import PlantBatch
    from marsis_sim.physics.plant_model import PlantModel
    params = [plant_parameters("predictive", vehicle={"damping_ratio": 0.02 if shared else 0.01 + 0.0001 * b})
              for b in range(B)]
    rng = np.random.default_rng(3)
    U = rng.normal(0.0, 0.05, (steps, B, 3))
    best = float("inf")
    for _ in range(repeats):
        pb = PlantBatch([PlantModel(p) for p in params])
        pb.prepare(dt)
        if pb._compiled(dt) is None:
            raise SystemExit("benchmark: the compiled plant step is not available (see ros_ws/colcon_build.log)")
        t = time.perf_counter()
        for k in range(steps):
            pb.step(dt, U[k])
            pb.outputs()
        best = min(best, time.perf_counter() - t)
    return 1e6 * best / (steps * B)


def step_profile(root: Path, dt: float = 0.1, steps: int = 2000, top: int = 12) -> dict:
    """Where one case's closed-loop step goes (the C flexible step, the flight software's law, the
    outputs): the 100 s doublet run under cProfile, the functions by their own time, with the
    step's cost without the profiler beside it [us per step]."""
    import cProfile
    import os
    import pstats
    os.environ["MARSIS_KERNEL"] = "c"
    sys.path.insert(0, str(root / "tests" / "helpers"))
    from inprocess import adcs_controller
    from marsis_sim.analysis.audit import doublet
    from marsis_sim.params import plant_parameters
    from marsis_sim.physics.plant_model import PlantModel
    from marsis_sim.simulate import simulate
    p = plant_parameters("predictive")
    ctrl = adcs_controller(root / "ros_ws" / "config", dt)
    m = PlantModel(p)
    m.prepare(dt)
    t = time.perf_counter()
    simulate(m, dt, steps, ctrl, doublet())
    plain_us = 1e6 * (time.perf_counter() - t) / steps
    m = PlantModel(p)
    m.prepare(dt)
    prof = cProfile.Profile()
    prof.enable()
    simulate(m, dt, steps, ctrl, doublet())
    prof.disable()
    st = pstats.Stats(prof)
    total = sum(v[2] for v in st.stats.values())
    rows = sorted(((v[2], v[0], f"{Path(k[0]).name}:{k[1]}({k[2]})") for k, v in st.stats.items()), reverse=True)[:top]
    return {"steps": steps, "us_per_step": plain_us, "profiled_us_per_step": 1e6 * total / steps,
            "top": [{"where": w, "calls_per_step": n / steps, "us_per_step": 1e6 * tt / steps, "share": tt / total}
                    for tt, n, w in rows]}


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
        print(f"  100 s scenario in process, 10 Hz, {'closed' if closed else 'open  '} loop, one case: "
              + " | ".join(cells))
    from benchmarks.runs import reference_s
    one = res["in_process_x_real_time"]["closed flexible (C step)"]
    per = res["batch64_x_real_time_per_case"] = batch_rate(root)
    ref = res["reference_s"] = reference_s()
    print(f"  the same closed loop, 64 cases of one vehicle stepped together: {per:7.1f}x real time per case; one "
          f"case alone {one:.1f}x (goal 2000x: {'met' if one >= 2000 else 'NOT met'}; the machine's reference loop "
          f"{ref:.3f} s then)")
    us = res["plant_step_us"] = {"one case": plant_step_us(1), "64 cases, one vehicle": plant_step_us(64),
                                 "64 cases, 64 vehicles": plant_step_us(64, steps=300, shared=False)}
    print("  the plant's step with its outputs (C), per case and step: "
          + ", ".join(f"{k} {v:.1f} us" for k, v in us.items())
          + f" (goal 30 us for one case: {'met' if us['one case'] <= 30 else 'NOT met'})")
    prof = res["step_profile"] = step_profile(root)
    print(f"  one case's closed-loop step (C step, flight software, outputs): {prof['us_per_step']:.0f} us; under "
          f"cProfile {prof['profiled_us_per_step']:.0f} us, by own time:")
    for r in prof["top"]:
        print(f"    {r['us_per_step']:7.1f} us  {100 * r['share']:4.1f} %  {r['calls_per_step']:5.1f}/step  {r['where']}")
    return res
