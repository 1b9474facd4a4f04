# Gains of the template controller, body axes X, Y, Z (paper axes roll, yaw, pitch).
# Copied from the paper's Table 3 (the shipped flight software holds the same in
# ros_ws/config/adcs.yaml); yours go here.
kp_nm_per_rad: [170.28, 47.300, 170.28]
kd_nms_per_rad: [395.82, 109.95, 395.82]
