# The paper's open-loop run (Figs. 3-5): the same doublet, no attitude control (no ADCS node),
# the flexible vehicle of the `calibrated` parameter set (its bus pitch inertia fitted to the
# paper's 0.0835 Hz open-loop bus oscillation: the paper's dynamics, with a bus no mass budget
# allows) with 2 % structural damping. Control period 0.1 s.
name: paper_open_loop_flex_2pct
duration_s: 100.0
step_s: 0.1
mode: lockstep
out_dir: bags
params_dir: ../config
nodes:
  recorder: {params: [recorder.yaml]}
  plant: {params: [timing.yaml, spacecraft.yaml, orbit.yaml, plant.yaml, booms_calibrated.yaml, vehicle_calibrated.yaml]}
  disturbance: {params: [timing.yaml, disturbance.yaml]}
  scene: {params: [scene.yaml]}        # the spacecraft in 3D (/marsis/scene, /tf); never waited for
