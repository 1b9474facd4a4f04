# The paper's scenario on the `predictive` vehicle (the bus of the mass budget, no frequency
# used to build it: a real Mars Express could have it; its pitch-coupled mode is at 0.12 Hz, not the
# paper's 0.0835 Hz). Otherwise as paper_open_loop_flex_2pct:
# the paper's open-loop run (Figs. 3-5): the same doublet, no attitude control (no ADCS node),
# the flexible vehicle with 2 % structural damping. Control period 0.1 s.
name: predictive_open_loop_flex_2pct
duration_s: 100.0
step_s: 0.1
mode: lockstep
out_dir: bags
params_dir: ../config
nodes:
  recorder: {params: [recorder.yaml]}
  plant: {params: [timing.yaml, spacecraft.yaml, orbit.yaml, plant.yaml, booms_calibrated.yaml, vehicle.yaml]}
  disturbance: {params: [timing.yaml, disturbance.yaml]}
  scene: {params: [scene.yaml]}        # the spacecraft in 3D (/marsis/scene, /tf); never waited for
