# Status of the attitude control software, once per control step.
# Axes as in AttitudeState.msg: roll about body X, yaw about body Y, pitch about body Z.

uint8 MODE_STANDBY=0            # no command issued (inputs incomplete)
uint8 MODE_NADIR_HOLD=1         # PD + feedforward holding the nominal LVLH attitude
uint8 MODE_FAULT=2              # an input was invalid; zero torque commanded
uint8 MODE_SAFE=3               # Sun acquisition on the thrusters (marsis_adcs.safe_mode)
uint8 MODE_INERTIAL=4           # holding an inertial attitude
uint8 MODE_SLEW=5               # an eigenaxis slew (to an inertial target, or back to nadir)

std_msgs/Header header          # stamp = simulation time of the state answered
uint64 step                     # lock-step index k answered
uint8 mode
string detail                   # human-readable reason for FAULT, else empty

geometry_msgs/Vector3 attitude_error_rad        # eigenaxis * angle of the error, body axes [rad]
float64 attitude_error_angle_rad                # eigenangle of the error, in [0, pi] [rad]
geometry_msgs/Vector3 rate_error_rad_s          # omega_cmd - omega_est, body axes [rad/s]
geometry_msgs/Vector3 torque_request_body_nm    # control law output, before allocation [N m]
geometry_msgs/Vector3 torque_allocated_body_nm  # torque the limited wheel commands deliver [N m]
float64[] motor_torque_nm                       # the command sent, per wheel [N m]
bool[] torque_limited                           # wheel command clipped by the torque limit
bool[] momentum_limited                         # wheel command cut by the momentum limit
bool[] wheel_in_use                             # false: isolated by the wheels' FDIR, commanded no more
float64[] wheel_residual_nms                    # the FDIR's tachometer residual over its window [N m s]
                                                # (empty: no wheel FDIR in the parameters)
