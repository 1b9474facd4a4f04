# Motor torque request for each reaction wheel, from the flight software to the plant.
# It holds over [t_k, t_k + dt) for the step it names (zero-order hold).
# Sign: positive accelerates wheel i about +a_i; the bus receives -torque * a_i.

std_msgs/Header header          # stamp = simulation time of the state this command answers
uint64 step                     # lock-step index k of the state this command answers
float64[] motor_torque_nm       # one per wheel, in the plant's wheel order [N m]; finite
float64[] thruster_on_time_s    # empty: no thruster fires; else one per thruster of thrusters.yaml (its units'
                                # names in sorted order), the on-time in this period [s]: a pulse
                                # shorter than the minimum on-time is not fired, a longer one than
                                # the period is cut to it
