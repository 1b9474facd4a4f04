# The flight software's modes (marsis_adcs.modes, .guidance, .safe_mode). Version 1. SI units.
# Given to the ADCS after adcs.yaml (and orbit.yaml: its GM predicts the LVLH frame on the way
# back to nadir); a flight software without this file has the nadir hold
# alone (the paper's scenarios). [A]: an assumption of this project, its reason stated.
adcs:
  ros__parameters:
    modes:
      slew:                            # eigenaxis slews (to an inertial target, back to nadir)
        max_rate_rad_s: 0.002          # [A] 0.11 deg/s: 2.8 N m s on the calibrated vehicle's 1414 kg m^2
                                       # pitch, under a third of the four wheels' 10 N m s each
        max_accel_rad_s2: 5.0e-5       # [A] 0.07 N m on 1414 kg m^2, a fourteenth of a wheel's 1 N m:
                                       # the PD's own correction and the booms' answer keep their room
      safe:                            # Sun acquisition on the thrusters (needs sensors: flown, thrusters.yaml)
        sun_axis_body: [1.0, 0.0, 0.0] # [A] +X: the wings (along +/-Z) turn about Z, so a Sun in the
                                       # X-Y plane lights them; +X is the +X sun sensor's boresight
        kp_nm_per_rad: 3.5             # [A] wn 0.05 rad/s on ~1400 kg m^2
        kd_nms_per_rad: 100.0          # [A] zeta 0.7 with it
        max_torque_nm: 5.0             # [A] a quarter of a thruster pair's 22 N m
        deadband_rad: 0.02             # [A] 1.1 deg: nothing fires inside it (and below the rate's)
        deadband_rad_s: 2.0e-4         # [A] 0.011 deg/s, about a pair's minimum impulse on the bus
        search_rate_rad_s: 0.01        # [A] 0.57 deg/s: half a turn in 5.2 min with no Sun in sight
        acquired_rad: 0.035            # [A] 2 deg of the Sun on its axis ...
        acquired_rad_s: 5.0e-4         # [A] ... with the rates under 0.03 deg/s ...
        acquired_s: 30.0               # [A] ... for 30 s: the Sun acquired
        sun_memory_s: 120.0            # [A] the Sun out of every head's field: its last direction,
                                       # carried along by the gyros, is steered to this long before
                                       # the search starts again
