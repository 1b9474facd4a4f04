# The flight software's modes by its on-board timeline: nadir hold; an inertial hold (the nadir
# attitude brought to rest at modes.yaml's acceleration, 24 s); an eigenaxis slew to an inertial
# target (modes.yaml's rate and acceleration limits); a telecommand it refuses (an off-loading
# during the slew: the mode's rules); and the way back to nadir (a slew to where the spin-up to
# the orbit rate must start, then the spin-up). The calibrated flexible vehicle on Mars Express's
# four wheels, the ideal sensors, no disturbance but gravity gradient. Every transition is an
# event (/marsis/events); the modes and the slew's progress are in the housekeeping.
name: slew_and_back
duration_s: 900.0
step_s: 0.1
mode: lockstep
out_dir: bags
params_dir: ../config
nodes:
  recorder: {params: [recorder.yaml]}
  plant: {params: [timing.yaml, spacecraft.yaml, orbit.yaml, plant.yaml, booms_calibrated.yaml, vehicle_calibrated.yaml,
                   wheels_four.yaml]}
  adcs: {params: [timing.yaml, spacecraft.yaml, wheels_four.yaml, orbit.yaml, adcs_inertia_calibrated.yaml, adcs.yaml,
                  modes.yaml]}
telecommands:
  - {at_s: 10.0, command: set_mode, mode: inertial}
  - {at_s: 40.0, command: slew, target_q_mci_to_body: [0.5762610328, -0.3797960873, 0.580942338, 0.4314906187]}
    # (20 deg about body X from the LVLH attitude at 20 s)
  - {at_s: 60.0, command: unload}
  - {at_s: 300.0, command: set_mode, mode: nadir}
