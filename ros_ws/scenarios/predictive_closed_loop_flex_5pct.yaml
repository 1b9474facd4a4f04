# The paper's scenario on the `predictive` vehicle (the bus of the mass budget, no frequency
# used to build it: a real Mars Express could have it; its pitch-coupled mode is at 0.12 Hz, not the
# paper's 0.0835 Hz). Otherwise as paper_closed_loop_flex_5pct:
# the paper's pitch torque-doublet scenario, closed loop (PD + feedforward, Table 3 gains), with
# the flexible vehicle and 5 % structural damping of the booms.
# 100 s around periapsis; +0.33 N m for 6 s then -0.33 N m for 6 s on the pitch wheel from t = 10 s.
# Control period 0.1 s (10 Hz): the paper gives none; 10 Hz is a common attitude-control rate,
# over 100 times the loop's bandwidth (the sampled and continuous loops' lightly damped poles agree
# to 1 %, the heavily damped ones to 6 %, tested).
name: predictive_closed_loop_flex_5pct
duration_s: 100.0
step_s: 0.1
mode: lockstep
out_dir: bags                 # relative to the repository root
params_dir: ../config         # relative to this file
nodes:
  recorder: {params: [recorder.yaml]}
  plant:
    params: [timing.yaml, spacecraft.yaml, orbit.yaml, plant.yaml, booms_calibrated.yaml, vehicle.yaml]
    overrides: {vehicle: {damping_ratio: 0.05}}
  disturbance: {params: [timing.yaml, disturbance.yaml]}
  scene: {params: [scene.yaml]}        # the spacecraft in 3D (/marsis/scene, /tf); never waited for
  adcs: {params: [timing.yaml, spacecraft.yaml, adcs_inertia_predictive.yaml, adcs.yaml]}
