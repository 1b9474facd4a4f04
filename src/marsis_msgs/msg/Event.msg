# An event of the run, published as it happens: a command the plant rejected, a watchdog
# action, a wheel failure, a fault the fault injector applied. Recorded in the bag beside the
# data, so that a run's verdict can name what happened and when.

uint8 INFO=0
uint8 WARN=1
uint8 ERROR=2

std_msgs/Header header          # stamp = simulation time of the step it concerns
uint64 step                     # lock-step index k it concerns
uint8 severity
string source                   # the node that raised it (plant, faults)
string code                     # machine-readable: invalid_command, missing_command, watchdog_zero,
                                # watchdog_recovered, wheel_failure, fault_delay, fault_drop,
                                # fault_corrupt, fault_sensor
string text                     # one line for a human
