# The flight software's housekeeping, once per second of simulation (and at every change of
# mode): what an operator watches.

std_msgs/Header header          # stamp = the step's simulation time
uint64 step
string mode                     # standby | nadir | fault | safe | inertial | slew
string detail                   # the mode's detail (a slew's target and time to go; safe: Sun seen or searching)
string[] wheel_names
float64[] wheel_speed_rad_s     # relative to the bus [rad/s]
float64[] wheel_momentum_nms
bool[] wheel_in_use             # false: isolated by the FDIR
bool fdir_wheels_enabled
float64[] fdir_wheel_residual_nms
float64 attitude_sigma_rad      # the estimate's largest 1-sigma attitude error (NaN: the truth is read)
float64[] covariance            # the estimate's 6 x 6 covariance, row-major (empty: none)
float64 propellant_used_kg      # by the thrusters the software fired (its own count)
bool unloading                  # a wheel off-loading in progress
uint32 telecommands_accepted
uint32 telecommands_refused
