# What the sensors delivered to the flight software in one lock-step period, published by
# the sensors node once per step k: the gyro samples of the period (also published one by one
# as sensor_msgs/Imu on /marsis/sensors/gyro, right after this frame, for any other reader),
# the star tracker measurements delivered in it and the sun sensors'. The flight software
# answers step k from this frame (and the step's wheel and orbit states).

std_msgs/Header header          # stamp = simulation time of step k (the period's end)
uint64 step                     # lock-step index k
uint32 gyro_samples             # gyro samples of this period (stamped in (t_k - dt, t_k])
int64[] gyro_stamp_ns           # each sample's stamp (the end of its interval), ns since the stamps' epoch
float64[] gyro_rate_rad_s       # each sample's mean rate over its interval, gyro axes: 3 per sample [rad/s]
StarTrackerMeasurement[] star_trackers   # measurements delivered in this period (taken earlier)
SunSensorMeasurement[] sun_sensors       # measurements taken at this period's end
