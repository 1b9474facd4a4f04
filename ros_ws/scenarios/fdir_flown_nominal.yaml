# The wheels' FDIR with nothing failing, on the sensors Mars Express flew: the periapsis doublet
# on the bus (as fdir_wheel_failure, without the failure), the calibrated flexible vehicle on four
# wheels, the flight software estimating its attitude on board (its body rate, which the
# tachometer residual reads, is the estimate's). A false alarm is an isolation here; the
# campaign fdir_false_alarms counts them over dispersed sensors.
name: fdir_flown_nominal
duration_s: 100.0
step_s: 0.1
mode: lockstep
sensors: flown
out_dir: bags
params_dir: ../config
nodes:
  recorder: {params: [recorder.yaml]}
  plant: {params: [timing.yaml, spacecraft.yaml, orbit.yaml, plant.yaml, booms_calibrated.yaml, vehicle_calibrated.yaml,
                   wheels_four.yaml]}
  disturbance:
    params: [timing.yaml, disturbance.yaml]
    overrides: {profile: {route: external}}
  sensors: {params: [timing.yaml, orbit.yaml, sensors.yaml]}
  adcs: {params: [timing.yaml, spacecraft.yaml, wheels_four.yaml, adcs_inertia_calibrated.yaml, adcs.yaml, fdir.yaml]}
