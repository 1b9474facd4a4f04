# Lock-step timing shared by every node. Version 1.
/**:
  ros__parameters:
    step_s: 0.01                     # control / integration period [s] (100 Hz)
