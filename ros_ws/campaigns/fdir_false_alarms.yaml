# False alarms of the wheels' FDIR: 1000 nominal runs of the flown doublet (fdir_flown_nominal)
# over the uncertainties of the sensors' figures, the controller and the doublet's time; a run
# passes when no wheel is isolated (fdir_nominal.yaml). With none isolated, the report's
# Clopper-Pearson bound is the false-alarm rate that 1000 runs demonstrate (per run of 100 s,
# and per hour of flight). Version 1. Every case draws its own sensor noise.
# Sources: [A] the project's assumption of a realistic uncertainty.
campaign:
  name: fdir_false_alarms
  scenario: fdir_flown_nominal.yaml
  requirements: fdir_nominal.yaml
  cases: 1000
  seed: 20261222
  tier: inprocess
  sampling: random
  batch_cases: 16
  case_timeout_s: 120
dispersions:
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
