# Keplerian Mars orbit of Mars Express near periapsis. Version 1. SI units, angles in degrees.
/**:
  ros__parameters:
    orbit:
      mu_m3_s2: 4.282837e+13         # Mars GM (JPL planetary constants)
      mars_radius_m: 3389500.0       # Mars volumetric mean radius (altitude reference)
      periapsis_altitude_m: 250000.0 # paper: 250 km periapsis altitude
      apoapsis_altitude_m: 15000000.0 # paper: 15,000 km apoapsis altitude
      inclination_deg: 86.35         # Mars Express near-polar orbit (ESA); irrelevant to the dynamics in LVLH
      raan_deg: 0.0                  # not given; any value (the dynamics in LVLH do not depend on it)
      arg_periapsis_deg: 0.0         # not given; any value
      t_periapsis_s: 50.0            # simulation time of periapsis: the 100 s run is centred on it
