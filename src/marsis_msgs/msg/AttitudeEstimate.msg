# The flight software's on-board attitude estimate (gyro-stellar MEKF), once per step. Frames
# as in AttitudeState.msg. Its names end in _est: the truth is AttitudeState's.

std_msgs/Header header          # stamp = simulation time of step k
uint64 step                     # lock-step index k
bool valid                      # false until the first valid star tracker measurement
geometry_msgs/Quaternion q_mci_to_body_est     # [-]
geometry_msgs/Quaternion q_lvlh_to_body_est    # from the navigation solution's LVLH [-]
geometry_msgs/Vector3 omega_body_mci_rad_s_est # the gyros' last rate less the bias, body axes [rad/s]
geometry_msgs/Vector3 gyro_bias_rad_s_est      # body axes [rad/s]
float64[36] covariance          # 6 x 6, row major: attitude error (small rotation, body axes,
                                # rad) then gyro bias (rad/s)
float64 star_tracker_nis        # the last update's normalised innovation squared (NaN: none yet)
