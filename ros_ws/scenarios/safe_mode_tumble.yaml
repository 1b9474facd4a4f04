# Safe mode from a tumble: the spacecraft starts turning at 1.6 deg/s (0.01, -0.015, 0.02 rad/s
# in body axes) and the ground's first telecommand puts the flight software in safe mode: it
# damps the rates and turns its +X axis onto the Sun with the thrusters, on the gyros and the two
# coarse sun sensors (modes.yaml's safe mode; the wheels are commanded nothing). Once the Sun is
# acquired a second telecommand brings it back to nadir; one sent before (at 60 s) is refused.
# The flown sensors, the calibrated flexible vehicle on four wheels, the eight thrusters.
name: safe_mode_tumble
duration_s: 1200.0
step_s: 0.1
mode: lockstep
sensors: flown
out_dir: bags
params_dir: ../config
nodes:
  recorder: {params: [recorder.yaml]}
  plant:
    params: [timing.yaml, spacecraft.yaml, orbit.yaml, plant.yaml, booms_calibrated.yaml, vehicle_calibrated.yaml,
             wheels_four.yaml, thrusters.yaml]
    overrides: {plant: {initial: {omega_body_lvlh_rad_s: [0.01, -0.015, 0.02]}}}
  sensors: {params: [timing.yaml, orbit.yaml, sensors.yaml]}
  adcs: {params: [timing.yaml, spacecraft.yaml, wheels_four.yaml, orbit.yaml, adcs_inertia_calibrated.yaml, adcs.yaml,
                  thrusters.yaml, modes.yaml]}
telecommands:
  - {at_s: 1.0, command: set_mode, mode: safe}
  - {at_s: 60.0, command: set_mode, mode: nadir}
  - {at_s: 250.0, command: set_mode, mode: nadir}
