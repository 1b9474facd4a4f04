# The paper's pitch torque-doublet scenario, closed loop (PD + feedforward, Table 3 gains).
# 100 s around periapsis; +0.33 N m for 6 s then -0.33 N m for 6 s on the pitch wheel from t = 10 s.
name: paper_closed_loop
duration_s: 100.0
step_s: 0.01
mode: lockstep
out_dir: bags                 # relative to the repository root
params_dir: ../config         # relative to this file
nodes:
  recorder: {params: [recorder.yaml]}
  plant: {params: [timing.yaml, spacecraft.yaml, orbit.yaml, plant.yaml]}
  disturbance: {params: [timing.yaml, disturbance.yaml]}
  adcs: {params: [timing.yaml, spacecraft.yaml, adcs.yaml]}
