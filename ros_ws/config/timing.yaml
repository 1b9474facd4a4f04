# Lock-step timing shared by every node. Version 1.
/**:
  ros__parameters:
    step_s: 0.01                     # control / integration period [s] (100 Hz)
    # Mission epoch: ROS time (stamps, /clock, bag log times) = epoch + simulation time.
    # [A] a chosen instant, not an ephemeris, a few days after the MARSIS booms were deployed
    # in June 2005: simulation time 0 (the plant's t_start_s counts from it); the paper
    # scenario's periapsis passage comes at orbit.t_periapsis_s = 50 s after it, in the middle
    # of its 100 s. A scenario's `epoch_utc` key sets another.
    epoch_utc: "2005-06-20T00:00:00Z"
