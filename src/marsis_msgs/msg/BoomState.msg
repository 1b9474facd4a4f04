# Flexible-appendage state, published by the plant once per step.
# Empty arrays for a rigid plant.

std_msgs/Header header          # stamp = simulation time of this step
uint64 step                     # lock-step index k

string[] boom_names
geometry_msgs/Vector3[] tip_deflection_body_m  # elastic tip displacement of each boom, body axes [m]
float64[] modal_coordinates     # mass-normalised modal coordinates eta [sqrt(kg) m]
float64[] modal_rates           # d(eta)/dt [sqrt(kg) m/s]
