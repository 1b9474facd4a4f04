# Reaction-wheel assembly state, published by the plant once per step.
# Wheel i spins about the unit axis a_i (body frame) given by the plant's wheel parameters.
# Sign convention (as Basilisk): a positive motor torque accelerates the wheel about +a_i
# and applies -torque * a_i to the bus.

std_msgs/Header header          # stamp = simulation time of this step
uint64 step                     # lock-step index k

string[] wheel_names
geometry_msgs/Vector3[] axis_body       # spin axis of each wheel, body frame [-]
float64[] speed_rad_s                   # spin rate relative to the bus [rad/s]
float64[] momentum_nms                  # spin momentum J_s * speed relative to the bus [N m s]
float64[] applied_torque_nm             # motor torque applied over the previous step, after limits [N m]
bool[] torque_saturated                 # true if the torque limit clipped the last request
bool[] momentum_saturated               # true if the momentum limit is reached
geometry_msgs/Vector3 momentum_body_nms # sum of a_i * momentum_i, body frame [N m s]
