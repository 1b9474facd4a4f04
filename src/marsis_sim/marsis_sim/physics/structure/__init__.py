"""Structural dynamics of the MARSIS booms (pure numpy/scipy, no ROS)."""
