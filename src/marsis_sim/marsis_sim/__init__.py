"""marsis_sim."""
