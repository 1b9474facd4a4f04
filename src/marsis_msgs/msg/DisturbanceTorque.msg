# Disturbance torque for one step, from the disturbance node to the plant.
# ROUTE_WHEELS: the plant produces it with the reaction wheels (it is added to the wheels'
#   commanded motor torques, as in the paper: "reaction wheels used to both disturb and
#   control"), so the wheels absorb the momentum and their limits apply.
# ROUTE_EXTERNAL: applied to the bus as an external torque (no wheel involvement).

uint8 ROUTE_WHEELS=0
uint8 ROUTE_EXTERNAL=1

std_msgs/Header header          # stamp = simulation time of the step it applies to
uint64 step                     # lock-step index k; holds over [t_k, t_k + dt)
uint8 route
geometry_msgs/Vector3 torque_body_nm  # torque on the bus, body axes [N m]; finite
