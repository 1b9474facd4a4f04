# One coarse sun sensor's measurement (the safe mode's Sun acquisition). Frames as in
# AttitudeState.msg.

std_msgs/Header header          # stamp = the time it was taken; frame_id = the sensor's name
string sensor                   # css_plus_x, css_minus_x (ros_ws/config/sensors.yaml)
bool valid                      # false: the Sun outside its field of view, or Mars's shadow
uint8 STATUS_OK=0
uint8 STATUS_FIELD_OF_VIEW=1    # the Sun outside the field of view
uint8 STATUS_ECLIPSE=2          # the spacecraft in Mars's shadow
uint8 status
geometry_msgs/Vector3 sun_body  # unit vector to the Sun, body axes (zero when not valid) [-]
