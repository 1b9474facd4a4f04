# MCAP recorder. Version 1.
recorder:
  ros__parameters:
    discovery_period_s: 0.05         # how often the graph is scanned for new topics
    exclude_regex: ""                # topics matching it are never recorded (Python re)
    status_topic: /marsis/recorder/status
    progress_topic: /marsis/attitude # counted for the plant's flow control
    status_every_n: 20               # publish progress every n messages on that topic
    drain_quiet_s: 0.1               # at shutdown: drain until this long without a message
    drain_writers_s: 3.0             # ... and first while a node of another process still publishes (at most this long)
