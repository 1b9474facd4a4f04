# The paper's closed-loop doublet (paper_closed_loop_flex_2pct) over the uncertainties a
# verification campaign disperses, judged by the paper's requirements. Version 1.
# 1109 cases: were none to fail, they would show the requirements met in at least 99.73 % of
# cases with 95 % confidence (success-run theorem: n = ln(1 - C) / ln(R)); what they find is
# `marsis campaign report`'s (the campaigns tutorial quotes the last measured run).
# The runs last 130 s, not the paper's 100 s: the settling requirement (within 75 s of the
# doublet's end, which comes up to 24 s in) must be seen to hold for a period of the residual
# oscillation (about 16 s) before the run ends, else it is not evaluable and fails.
# Sources: [A] the project's assumption of a realistic uncertainty, [P] the paper.
campaign:
  name: paper_closed_loop
  scenario: paper_closed_loop_flex_2pct.yaml
  requirements: paper_closed_loop.yaml
  cases: 1109
  seed: 20261217
  tier: inprocess
  sampling: random
  batch_cases: 64                  # cases stepped together (arrays): ~2x faster per case than 16
  case_timeout_s: 120
dispersions:
  run_length:                      # long enough to judge the settling (see above)
    path: scenario.duration_s
    value: {dist: fixed, value: 130.0}
  bus_inertia:                     # [A] +/-10 % on each principal moment, axes within ~1 deg
    inertia: nodes.plant.vehicle.bus.inertia_kgm2
    scale: {dist: uniform, low: 0.9, high: 1.1}
    rotation_deg: {dist: truncnormal, mean: 0.0, sigma: 1.0, low: -3.0, high: 3.0}
  structural_damping:              # [P] the paper's 2 % and 5 %, and between
    path: nodes.plant.vehicle.damping_ratio
    value: {dist: uniform, low: 0.01, high: 0.05}
  dipole_root_springs:             # [A] +/-10 % on the water-tank values (both directions)
    paths: [nodes.plant.booms.dipole.root.k_about_y_nm_per_rad, nodes.plant.booms.dipole.root.k_about_z_nm_per_rad]
    scale: {dist: uniform, low: 0.9, high: 1.1}
  monopole_root_springs:           # [A] as the dipoles'
    paths: [nodes.plant.booms.monopole.root.k_about_y_nm_per_rad, nodes.plant.booms.monopole.root.k_about_z_nm_per_rad]
    scale: {dist: uniform, low: 0.9, high: 1.1}
  pitch_kp:                        # [A] +/-10 % on each Table 3 gain
    path: nodes.adcs.gains.pitch.kp_nm_per_rad
    scale: {dist: uniform, low: 0.9, high: 1.1}
  pitch_kd:
    path: nodes.adcs.gains.pitch.kd_nms_per_rad
    scale: {dist: uniform, low: 0.9, high: 1.1}
  roll_gains:
    paths: [nodes.adcs.gains.roll.kp_nm_per_rad, nodes.adcs.gains.roll.kd_nms_per_rad]
    scale: {dist: uniform, low: 0.9, high: 1.1}
  yaw_gains:
    paths: [nodes.adcs.gains.yaw.kp_nm_per_rad, nodes.adcs.gains.yaw.kd_nms_per_rad]
    scale: {dist: uniform, low: 0.9, high: 1.1}
  attitude_noise:                  # [A] a star tracker's white noise, per axis, up to 0.4 arcsec
    path: faults.sensor.attitude_noise_rad
    value: {dist: uniform, low: 0.0, high: 2.0e-6}
  rate_noise:                      # [A] a gyro's white noise, per axis
    path: faults.sensor.rate_noise_rad_s
    value: {dist: uniform, low: 0.0, high: 1.0e-7}
  pitch_attitude_bias:             # [A] 1 arcsec (1 sigma) of alignment error about pitch
    path: faults.sensor.attitude_bias_rad[2]
    value: {dist: normal, mean: 0.0, sigma: 4.8e-6}
  pitch_rate_bias:                 # [A] a gyro bias about pitch
    path: faults.sensor.rate_bias_rad_s[2]
    value: {dist: normal, mean: 0.0, sigma: 1.0e-8}
  doublet_start:                   # [A] when the doublet comes
    path: nodes.disturbance.profile.start_s
    value: {dist: uniform, low: 8.0, high: 12.0}
  doublet_amplitude:               # [A] +/-10 % on the paper's 0.33 N m
    path: nodes.disturbance.profile.amplitude_nm
    scale: {dist: uniform, low: 0.9, high: 1.1}
