# The paper's closed-loop doublet on the sensors Mars Express flew (flown_closed_loop_flex_2pct:
# its gyros and star trackers, the on-board MEKF) over the uncertainties of the sensors' figures,
# the vehicle and the controller, judged by the pointing requirements over the campaign
# (flown_pointing.yaml: ECSS's ensemble and mixed interpretations, in `marsis campaign report`).
# Version 1. Every case draws its own sensor noise (the sensors' seeds from the case's stream).
# 200 cases: an ensemble level at 99 % with 95 % confidence needs 299 cases; at 95 %, 59.
# Sources: [A] the project's assumption of a realistic uncertainty, [P] the paper.
campaign:
  name: flown_closed_loop
  scenario: flown_closed_loop_flex_2pct.yaml
  requirements: flown_pointing.yaml
  cases: 200
  seed: 20261220
  tier: inprocess
  sampling: random
  batch_cases: 16
  case_timeout_s: 120
dispersions:
  structural_damping:              # [P] the paper's 2 % and 5 %, and between
    path: nodes.plant.vehicle.damping_ratio
    value: {dist: uniform, low: 0.01, high: 0.05}
  pitch_gains:                     # [A] +/-10 % on the Table 3 gains
    paths: [nodes.adcs.gains.pitch.kp_nm_per_rad, nodes.adcs.gains.pitch.kd_nms_per_rad]
    scale: {dist: uniform, low: 0.9, high: 1.1}
  tracker_noise:                   # [A] a tracker's noise from half to twice the datasheet's
    paths: [nodes.sensors.star_trackers.str_a.noise_cross_boresight_rad,
            nodes.sensors.star_trackers.str_b.noise_cross_boresight_rad]
    scale: {dist: uniform, low: 0.5, high: 2.0}
  gyro_angle_random_walk:          # [A] as the trackers'
    path: nodes.sensors.gyros.angle_random_walk_rad_sqrt_s
    scale: {dist: uniform, low: 0.5, high: 2.0}
  gyro_bias_instability:           # [A]
    path: nodes.sensors.gyros.bias_instability_rad_s
    scale: {dist: uniform, low: 0.5, high: 2.0}
  doublet_start:                   # [A] when the doublet comes
    path: nodes.disturbance.profile.start_s
    value: {dist: uniform, low: 8.0, high: 12.0}
