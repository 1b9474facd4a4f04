# What the wheels' FDIR must do when a wheel fails at the periapsis doublet (fdir_wheel_failure:
# four wheels, the doublet on the bus). Version 1. Origins: [M] the project's choice, with how
# it was derived.
requirements:
  fdir:
    max_detection_s: 2.0           # [M] the window (1 s) and the persistence (0.3 s) of fdir.yaml,
                                   # and the 0.7 s a friction growing at 0.01 N m/s (the slowest
                                   # the campaign draws) takes to give the threshold's impulse
    no_false_alarm: true           # only the failed wheel is isolated, and only once it has failed
  max_pointing_error_deg:          # [M] on three wheels. A seized wheel's momentum passes to the bus
    roll: 0.05                     # within a step, which no FDIR can undo; the closed loop's impulse
    pitch: 0.13                    # response (wn 0.372 rad/s, zeta 0.43: Table 3) turns it into
    yaw: 0.12                      # 0.073 deg per N m s about roll or pitch and 0.263 about yaw, times
                                   # its component along the axis: up to 0.75 N m s / sqrt(3) at the
                                   # doublet's peak, 0.032 deg in roll and 0.114 in yaw; pitch adds the
                                   # doublet's own 0.100 deg. Each bound is that, rounded up
