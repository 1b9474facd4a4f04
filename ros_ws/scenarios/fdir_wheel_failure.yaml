# A wheel that fails at the periapsis doublet, and the flight software's FDIR (fdir.yaml)
# isolating it: Mars Express's four wheels (wheels_four.yaml), the calibrated flexible vehicle
# in nadir hold, the paper's 0.33 N m pitch doublet from t = 10 s applied to the bus (an
# external torque: routed through a wheel, a torque the software did not command would look
# to its tachometer like a failure), and wheel rw_1 seizing at t = 12 s. The software detects
# it from the tachometer against its commands, isolates it and holds the attitude on the other
# three. Change faults.wheel_failure's kind (stuck, no_torque, friction with growth_nm_per_s)
# and wheel (rw_1 .. rw_4) to see the others.
name: fdir_wheel_failure
duration_s: 100.0
step_s: 0.1
mode: lockstep
out_dir: bags
params_dir: ../config
nodes:
  recorder: {params: [recorder.yaml]}
  plant: {params: [timing.yaml, spacecraft.yaml, orbit.yaml, plant.yaml, booms_calibrated.yaml, vehicle_calibrated.yaml,
                   wheels_four.yaml]}
  disturbance:
    params: [timing.yaml, disturbance.yaml]
    overrides: {profile: {route: external}}
  adcs: {params: [timing.yaml, spacecraft.yaml, wheels_four.yaml, adcs_inertia_calibrated.yaml, adcs.yaml, fdir.yaml]}
faults:
  wheel_failure: {wheel: rw_1, from_s: 12.0, kind: stuck}
