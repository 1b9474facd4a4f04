# The paper's closed loop (paper_closed_loop_flex_2pct, the `calibrated` vehicle) with its pitch disturbance as a
# piecewise-constant profile: 12 intervals of 1 s from t = 10 s, each amplitude x level. The
# levels here are the paper's doublet (+0.33 N m for 6 s, then -0.33 N m for 6 s); the
# worst-case search (ros_ws/campaigns/worst_disturbance.yaml) varies them within [-1, 1].
# 60 s: the peak pitch error and the peak tip deflection come within 20 s of the profile's end.
name: worst_disturbance
duration_s: 60.0
step_s: 0.1
mode: lockstep
out_dir: bags
params_dir: ../config
nodes:
  recorder: {params: [recorder.yaml]}
  plant: {params: [timing.yaml, spacecraft.yaml, orbit.yaml, plant.yaml, booms_calibrated.yaml, vehicle_calibrated.yaml]}
  disturbance:
    params: [timing.yaml, disturbance.yaml]
    overrides:
      profile: {kind: piecewise, pulse_s: 1.0, start_s: 10.0,
                levels: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, -1.0, -1.0, -1.0, -1.0, -1.0, -1.0]}
  adcs: {params: [timing.yaml, spacecraft.yaml, adcs_inertia_calibrated.yaml, adcs.yaml]}
