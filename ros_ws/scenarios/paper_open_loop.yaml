# The paper's open-loop run: the same doublet, no attitude control (no ADCS node).
name: paper_open_loop
duration_s: 100.0
step_s: 0.01
mode: lockstep
out_dir: bags
params_dir: ../config
nodes:
  recorder: {params: [recorder.yaml]}
  plant: {params: [timing.yaml, spacecraft.yaml, orbit.yaml, plant.yaml]}
  disturbance: {params: [timing.yaml, disturbance.yaml]}
