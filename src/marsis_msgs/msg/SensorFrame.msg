# What the sensors delivered to the flight software in one lock-step period, published by
# the sensors node once per step k after that step's gyro samples (sensor_msgs/Imu on
# /marsis/sensors/gyro): the ADCS answers step k once it has this frame and its gyro samples.

std_msgs/Header header          # stamp = simulation time of step k (the period's end)
uint64 step                     # lock-step index k
uint32 gyro_samples             # Imu messages of this period (stamped in (t_k - dt, t_k])
StarTrackerMeasurement[] star_trackers   # measurements delivered in this period (taken earlier)
SunSensorMeasurement[] sun_sensors       # measurements taken at this period's end
