# Attitude control software (marsis_adcs). Version 3 (navigation.commands). Gains in body
# axes, SI units. [A]: an assumption of this project.
adcs:
  ros__parameters:
    gains:                           # paper Table 3
      roll:  {kp_nm_per_rad: 170.28, kd_nms_per_rad: 395.82}
      pitch: {kp_nm_per_rad: 170.28, kd_nms_per_rad: 395.82}
      yaw:   {kp_nm_per_rad: 47.300, kd_nms_per_rad: 109.95}
    control:
      feedforward: true              # J alpha_cmd term of eq. 28
    navigation:
      commands: true                 # false: the on-board navigation alone (sensors: flown): its estimate
                                     # published, no wheel command (another controller commands: marsis sil)
    estimation:                      # the on-board MEKF's own tuning (sensors: flown); the sensors'
                                     # figures it uses are their datasheet's, sensors.yaml's nominal ones
      initial_sigma_rad: 1.0e-3      # [A] the first star tracker solution's attitude, 1 sigma per axis
      initial_bias_sigma_rad_s: 5.0e-7   # [A] the gyros' bias at switch-on, 1 sigma (0.1 deg/h)
      history_s: 5.0                 # [A] how far back a time-tagged measurement may reach
    topics:
      attitude: /marsis/attitude
      wheels: /marsis/wheels
      orbit: /marsis/orbit
      command: /marsis/wheel_cmd
      status: /marsis/adcs/status
      sensor_frame: /marsis/sensors/frame
      estimate: /marsis/adcs/estimate
      events: /marsis/events         # the software's events (an FDIR isolation), beside the plant's
