# The paper's pitch torque-doublet scenario, closed loop (PD + feedforward, Table 3 gains), with
# the flexible vehicle of the `calibrated` parameter set (its bus pitch inertia fitted to the
# paper's 0.0835 Hz open-loop bus oscillation: the paper's dynamics, with a bus no mass budget allows) and 2 % structural damping of the booms.
# 100 s around periapsis; +0.33 N m for 6 s then -0.33 N m for 6 s on the pitch wheel from t = 10 s.
# Control period 0.1 s (10 Hz): the paper gives none; 10 Hz is a common attitude-control rate,
# over 100 times the loop's bandwidth (the sampled and continuous loops' lightly damped poles agree
# to 1 %, the heavily damped ones to 6 %, tested).
name: paper_closed_loop_flex_2pct
duration_s: 100.0
step_s: 0.1
mode: lockstep
out_dir: bags                 # relative to the repository root
params_dir: ../config         # relative to this file
nodes:
  recorder: {params: [recorder.yaml]}
  plant: {params: [timing.yaml, spacecraft.yaml, orbit.yaml, plant.yaml, booms_calibrated.yaml, vehicle_calibrated.yaml]}
  disturbance: {params: [timing.yaml, disturbance.yaml]}
  scene: {params: [scene.yaml]}        # the spacecraft in 3D (/marsis/scene, /tf); never waited for
  adcs: {params: [timing.yaml, spacecraft.yaml, adcs_inertia_calibrated.yaml, adcs.yaml]}
