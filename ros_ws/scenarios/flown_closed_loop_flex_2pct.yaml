# The paper's pitch torque-doublet, closed loop, on the sensors Mars Express flew: its gyros and
# star trackers (ros_ws/config/sensors.yaml, each figure with its source or marked an assumption)
# as the sensors node models them, the flight software estimating its attitude on board
# (gyro-stellar MEKF) and controlling on that estimate. Otherwise the paper's closed-loop
# scenario (paper_closed_loop_flex_2pct: the calibrated vehicle, 2 % structural damping).
# The flight software has no attitude until its first star tracker measurement (taken at 0.5 s,
# delivered 0.25 s later): it commands nothing before.
name: flown_closed_loop_flex_2pct
duration_s: 100.0
step_s: 0.1
mode: lockstep
sensors: flown
out_dir: bags
params_dir: ../config
nodes:
  recorder: {params: [recorder.yaml]}
  plant: {params: [timing.yaml, spacecraft.yaml, orbit.yaml, plant.yaml, booms_calibrated.yaml, vehicle_calibrated.yaml]}
  disturbance: {params: [timing.yaml, disturbance.yaml]}
  sensors: {params: [timing.yaml, orbit.yaml, sensors.yaml]}
  adcs: {params: [timing.yaml, spacecraft.yaml, adcs_inertia_calibrated.yaml, adcs.yaml]}
