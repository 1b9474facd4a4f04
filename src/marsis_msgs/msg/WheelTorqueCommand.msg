# Motor torque request for each reaction wheel, from the flight software to the plant.
# It holds over [t_k, t_k + dt) for the step it names (zero-order hold).
# Sign: positive accelerates wheel i about +a_i; the bus receives -torque * a_i.

std_msgs/Header header          # stamp = simulation time of the state this command answers
uint64 step                     # lock-step index k of the state this command answers
float64[] motor_torque_nm       # one per wheel, in the plant's wheel order [N m]; finite
