# Keplerian orbit of the spacecraft centre of mass, published by the plant once per step.
# MCI = Mars-centred inertial; LVLH as in AttitudeState.msg (x along-track, y nadir,
# z orbit normal); quaternion scalar last.

std_msgs/Header header          # stamp = simulation time of this step; frame_id = "mci"
uint64 step                     # lock-step index k

geometry_msgs/Point position_mci_m        # [m]
geometry_msgs/Vector3 velocity_mci_m_s    # [m/s]
float64 true_anomaly_rad                  # in (-pi, pi], 0 at periapsis
float64 radius_m                          # |r| [m]
float64 altitude_m                        # |r| minus the Mars mean radius [m]
float64 lvlh_rate_rad_s                   # LVLH rate relative to MCI, about LVLH z [rad/s]
float64 lvlh_accel_rad_s2                 # its time derivative [rad/s^2]
geometry_msgs/Quaternion q_mci_to_lvlh    # [-]
