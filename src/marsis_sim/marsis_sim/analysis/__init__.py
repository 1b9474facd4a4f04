"""Analysis of simulated and recorded runs (pure numpy/scipy, no ROS)."""
