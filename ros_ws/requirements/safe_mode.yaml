# Safe mode's Sun acquisition (modes.yaml's safe mode, safe_mode_tumble). Version 1.
# Origins: [M] the project's choice, with how it was derived.
requirements:
  safe_mode:
    max_acquisition_s: 1200.0      # [M] a damped tumble and the turn onto the Sun (about 200 s
                                   # from 1.6 deg/s), plus two half turns of the search (about Z,
                                   # then Y) at 0.01 rad/s (314 s each) when no head sees the Sun
