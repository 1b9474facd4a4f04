"""The truth model: frames, orbit, spacecraft, structure and the integrated vehicle (no ROS)."""
