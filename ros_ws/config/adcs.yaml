# Attitude control software (marsis_adcs). Version 1. Gains in body axes, SI units.
adcs:
  ros__parameters:
    gains:                           # paper Table 3
      roll:  {kp_nm_per_rad: 170.28, kd_nms_per_rad: 395.82}
      pitch: {kp_nm_per_rad: 170.28, kd_nms_per_rad: 395.82}
      yaw:   {kp_nm_per_rad: 47.300, kd_nms_per_rad: 109.95}
    control:
      feedforward: true              # J alpha_cmd term of eq. 28
    topics:
      attitude: /marsis/attitude
      wheels: /marsis/wheels
      orbit: /marsis/orbit
      command: /marsis/wheel_cmd
      status: /marsis/adcs/status
