# A whole orbit of nadir hold on the sensors Mars Express flew (flown_nadir_orbit: 9.75 h at
# 1 Hz, gravity gradient the only disturbance) as a campaign: its cases disperse the sensors'
# figures and the vehicle's damping. Version 1. It is what `marsis campaign booms
# flown_nadir_orbit` reads the booms' share of the science pointing from, away from any test
# input. Sources: [A] the project's assumption of a realistic uncertainty, [P] the paper.
campaign:
  name: flown_nadir_orbit
  scenario: flown_nadir_orbit.yaml
  requirements: flown_pointing.yaml
  cases: 20
  seed: 20261221
  tier: inprocess
  sampling: random
  batch_cases: 4
  case_timeout_s: 600
dispersions:
  structural_damping:              # [P] the paper's 2 % and 5 %, and between
    path: nodes.plant.vehicle.damping_ratio
    value: {dist: uniform, low: 0.01, high: 0.05}
  tracker_noise:                   # [A] a tracker's noise from half to twice the datasheet's
    paths: [nodes.sensors.star_trackers.str_a.noise_cross_boresight_rad,
            nodes.sensors.star_trackers.str_b.noise_cross_boresight_rad]
    scale: {dist: uniform, low: 0.5, high: 2.0}
  gyro_angle_random_walk:          # [A] as the trackers'
    path: nodes.sensors.gyros.angle_random_walk_rad_sqrt_s
    scale: {dist: uniform, low: 0.5, high: 2.0}
