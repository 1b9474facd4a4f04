# The reaction control thrusters: Mars Express's bipropellant system has eight 10 N thrusters,
# for wheel off-loading and attitude control in safe mode. Version 1. SI units. Read by the plant
# (the force and torque applied) and by the flight software (its allocation), the same file.
# Sources:
#  [E] ESA, Mars Express spacecraft pages (sci.esa.int/mars-express): eight 10 N thrusters of the
#      bipropellant system (MMH/MON), used for attitude control and wheel off-loading.
#  [M] mass_budget.yaml: the bus box 1.5 x 1.4 x 1.8 m (x, y, z) about the bus frame's origin.
#  [A] our assumption, stated with the figure.
# Layout [A]: two thrusters at each corner of the bus's -Y face (the zenith face, away from the
# nadir instruments), firing along the face's diagonals in the X-Z plane, one each way: every
# body axis then gets torque of either sign from a pair (yaw about Y as a pure couple; roll and
# pitch with a net force along Z or X, whose effect on the orbit is neglected: see
# marsis_sim.physics.thrusters).
/**:
  ros__parameters:
    thrusters:
      thrust_n: 10.0                  # [E] each
      isp_s: 290.0                    # [A] a 10 N MMH/MON thruster's steady-state specific impulse
      min_on_time_s: 0.01             # [A] the shortest pulse (the minimum impulse bit: 0.1 N s)
      units:
        thr_1: {position_bus_m: [0.75, -0.7, 0.9], direction_body: [-0.7071067811865476, 0.0, 0.7071067811865476]}
        thr_2: {position_bus_m: [0.75, -0.7, 0.9], direction_body: [0.7071067811865476, 0.0, -0.7071067811865476]}
        thr_3: {position_bus_m: [0.75, -0.7, -0.9], direction_body: [0.7071067811865476, 0.0, 0.7071067811865476]}
        thr_4: {position_bus_m: [0.75, -0.7, -0.9], direction_body: [-0.7071067811865476, 0.0, -0.7071067811865476]}
        thr_5: {position_bus_m: [-0.75, -0.7, 0.9], direction_body: [-0.7071067811865476, 0.0, -0.7071067811865476]}
        thr_6: {position_bus_m: [-0.75, -0.7, 0.9], direction_body: [0.7071067811865476, 0.0, 0.7071067811865476]}
        thr_7: {position_bus_m: [-0.75, -0.7, -0.9], direction_body: [0.7071067811865476, 0.0, -0.7071067811865476]}
        thr_8: {position_bus_m: [-0.75, -0.7, -0.9], direction_body: [-0.7071067811865476, 0.0, 0.7071067811865476]}
# The flight software's wheel off-loading (marsis_adcs.thrusters), for a flight software given
# this file: it starts when the wheels' momentum exceeds start_nms and ends below stop_nms.
adcs:
  ros__parameters:
    unloading:
      start_nms: 8.0                  # [A] 80 % of the wheels' 10 N m s storage (spacecraft.yaml)
      stop_nms: 1.0                   # [A]
      gain_per_s: 0.02                # [A] the torque asked per N m s left: a 50 s time constant
      max_torque_nm: 0.1              # [A] a tenth of a wheel's 1 N m: the wheels keep their margin to hold
      com_bus_m: [-0.0128, 0.0080, 0.0]   # [A] the centre of mass the software assumes (bus frame): the
                                          # calibrated vehicle's, to the millimetre
