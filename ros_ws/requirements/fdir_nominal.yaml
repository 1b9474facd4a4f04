# No false alarm of the wheels' FDIR in a nominal run (no failure). Version 1.
requirements:
  fdir:
    no_false_alarm: true           # no wheel isolated
