# Safe mode from any attitude and a tumble of up to 2 deg/s per axis (safe_mode_tumble's start,
# dispersed): how often is the Sun acquired within safe_mode.yaml's time, and how long it takes
# (the report's pass rate, with its Clopper-Pearson interval, and the measured times).
# Version 1. Sources: [A] the project's assumption.
campaign:
  name: safe_mode_acquisition
  scenario: safe_mode_tumble.yaml
  requirements: safe_mode.yaml
  cases: 48
  seed: 20261223
  tier: inprocess
  sampling: random
  batch_cases: 8
  case_timeout_s: 300
dispersions:
  run_length:                      # [A] safe mode alone: the return to nadir is another test
    path: scenario.duration_s
    value: {dist: fixed, value: 1600.0}
  roll:                            # [A] any attitude: roll, pitch, yaw (Z-X-Y), each uniform
    path: "nodes.plant.plant.initial.euler_lvlh_to_body_deg[0]"
    value: {dist: uniform, low: -180.0, high: 180.0}
  pitch:
    path: "nodes.plant.plant.initial.euler_lvlh_to_body_deg[1]"
    value: {dist: uniform, low: -180.0, high: 180.0}
  yaw:
    path: "nodes.plant.plant.initial.euler_lvlh_to_body_deg[2]"
    value: {dist: uniform, low: -180.0, high: 180.0}
  tumble_x:                        # [A] up to 2 deg/s about each axis
    path: "nodes.plant.plant.initial.omega_body_lvlh_rad_s[0]"
    value: {dist: uniform, low: -0.035, high: 0.035}
  tumble_y:
    path: "nodes.plant.plant.initial.omega_body_lvlh_rad_s[1]"
    value: {dist: uniform, low: -0.035, high: 0.035}
  tumble_z:
    path: "nodes.plant.plant.initial.omega_body_lvlh_rad_s[2]"
    value: {dist: uniform, low: -0.035, high: 0.035}
