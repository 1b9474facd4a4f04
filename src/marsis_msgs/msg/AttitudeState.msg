# Attitude of the spacecraft bus, published by the plant once per lock-step step.
#
# Frames:
#   MCI  : Mars-centred inertial (X to the vernal equinox, Z to the Mars north pole).
#   LVLH : local-vertical local-horizontal orbiting frame of this project:
#          x along-track (flight direction at periapsis), y nadir (towards Mars centre),
#          z orbit normal (h = r x v). Nominal attitude: body axes = LVLH axes.
#   body : bus frame. Paper axis names: roll about body X, yaw about body Y (nadir, the
#          monopole direction), pitch about body Z (orbit normal in the nominal attitude).
# Quaternions are Hamilton, scalar last (x, y, z, w) like geometry_msgs; q_a_to_b rotates
# frame a onto frame b, i.e. it maps a vector's coordinates in b to its coordinates in a
# (v_a = q_a_to_b * v_b * conj(q_a_to_b)).

std_msgs/Header header          # stamp = simulation (ROS) time of this step; frame_id = "body"
uint64 step                     # lock-step index k; the state holds at t = k * dt

geometry_msgs/Quaternion q_lvlh_to_body      # attitude of body relative to LVLH [-]
geometry_msgs/Quaternion q_mci_to_body       # attitude of body relative to MCI [-]
geometry_msgs/Vector3 omega_body_mci_rad_s   # body rate relative to MCI, in body axes [rad/s]
geometry_msgs/Vector3 omega_body_lvlh_rad_s  # body rate relative to LVLH, in body axes [rad/s]

# Euler angles of body relative to LVLH, intrinsic sequence Z-X-Y:
# first pitch about z, then roll about the new x, then yaw about the new y [rad].
float64 roll_rad                # about body X, in [-pi/2, pi/2]
float64 pitch_rad               # about body Z, in (-pi, pi]
float64 yaw_rad                 # about body Y, in (-pi, pi]
