"""Models of the sensors Mars Express's flight software read (no ROS): its ring laser gyros,
star trackers and sun sensors, each measuring the truth model's state with the errors of its
kind, from the figures of ``ros_ws/config/sensors.yaml``."""
