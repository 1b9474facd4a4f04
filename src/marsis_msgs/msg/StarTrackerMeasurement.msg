# One star tracker's attitude measurement, as the flight software receives it. Frames as in
# AttitudeState.msg; the tracker's own frame: its boresight is its z axis.

std_msgs/Header header          # stamp = the time the measurement was TAKEN (its time tag), not
                                # the time it arrives; frame_id = the tracker's name
string tracker                  # str_a, str_b (ros_ws/config/sensors.yaml)
bool valid                      # false: no attitude (inside an exclusion), q is then identity
uint8 STATUS_OK=0
uint8 STATUS_SUN_EXCLUSION=1    # the Sun inside its exclusion cone
uint8 STATUS_MARS_EXCLUSION=2   # the lit Mars disc inside its exclusion cone
uint8 STATUS_BLINDED=3          # blinded (a scenario's blinded_s window: stray light, a failure)
uint8 status
geometry_msgs/Quaternion q_mci_to_tracker   # the tracker frame's attitude relative to MCI [-]
