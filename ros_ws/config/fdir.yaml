# Failure detection, isolation and recovery of the flight software (marsis_adcs.fdir). Version 1.
# SI units. Given to the ADCS after adcs.yaml; a flight software without this file runs no FDIR
# (the paper's scenarios). [A]: an assumption of this project, its reason stated.
adcs:
  ros__parameters:
    fdir:
      wheels:                        # each wheel's tachometer against its commanded torque
        enabled: true
        # [A] 0.01 N m s: a tenth of what 0.1 N m, a tenth of the motor's 1 N m, gives in the
        # window; over a thousand times the residual with the flown gyros (0.2 kg m^2 times the
        # rate estimate's error: tests/test_fdir.py bounds it); the tachometers are perfect
        # here: a real one's noise would set the floor in flight
        threshold_nms: 0.01
        window_s: 1.0                # [A] the residual's window: ten control periods at 10 Hz
        persistence_s: 0.3           # [A] three periods beyond the threshold confirm a failure
      trackers:                      # each star tracker's measurements (sensors: flown)
        persistence_s: 2.0           # [A] no valid one for 2 s (8 of str_a's 4 Hz updates): dropped
      estimate:                      # the on-board estimate's own covariance (sensors: flown)
        max_sigma_rad: 1.0e-3        # [A] 0.057 deg, 1 sigma: half the 0.1 deg APE budget (pointing.yaml);
                                     # two minutes on the gyros alone (flown_blinded_tracker) reach 2.7e-5
        persistence_s: 60.0          # [A] that long above it: the attitude is lost, safe mode
