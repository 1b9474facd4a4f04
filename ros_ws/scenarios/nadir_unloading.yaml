# Wheel off-loading in nadir hold: the calibrated vehicle starts with 8.5 N m s in its pitch
# wheel (85 % of its storage), and the flight software takes it out with the thrusters
# (thrusters.yaml: eight 10 N thrusters, and its off-loading from 8 down to 1 N m s) while the
# wheels hold the attitude. The ideal sensors; no disturbance but gravity gradient. The plant
# publishes what the thrusters fired and the propellant used (/marsis/thrusters).
name: nadir_unloading
duration_s: 200.0
step_s: 0.1
mode: lockstep
out_dir: bags
params_dir: ../config
nodes:
  recorder: {params: [recorder.yaml]}
  plant:
    params: [timing.yaml, spacecraft.yaml, orbit.yaml, plant.yaml, booms_calibrated.yaml, vehicle_calibrated.yaml,
             thrusters.yaml]
    overrides: {plant: {initial: {wheel_speed_rad_s: [0.0, 0.0, 42.5]}}}
  adcs: {params: [timing.yaml, spacecraft.yaml, adcs_inertia_calibrated.yaml, adcs.yaml, thrusters.yaml]}
