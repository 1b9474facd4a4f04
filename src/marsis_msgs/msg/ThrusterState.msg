# What the reaction control thrusters fired over the period that ended at step k, and the
# propellant used since the run began. Published by the plant once per step when it has
# thrusters (thrusters.yaml).

std_msgs/Header header          # stamp = simulation time of step k
uint64 step                     # lock-step index k
string[] thruster_names         # thrusters.yaml's units, sorted
float64[] on_time_s             # the pulses fired over [t_(k-1), t_k) [s] (zeros at step 0)
float64[] torque_body_nm        # their mean torque over that period about the centre of mass, body axes (3)
float64 propellant_used_kg      # since the run began
