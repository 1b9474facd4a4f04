"""marsis_adcs."""
