# Momentum management through a periapsis pass in inertial pointing, as Mars Express holds its
# high-gain antenna on Earth: in nadir hold the gravity gradient's torque averages out over an
# orbit, in an inertial attitude it does not. The flight software slews to an attitude that
# periapsis (orbit.t_periapsis_s moved to 1500 s) finds 45 deg off the local vertical in pitch,
# where the gradient's torque is largest, and holds it; the pass builds about 0.45 N m s in the
# wheels (the test measures it): thrusters.yaml's 8 N m s start would take some fifteen passes,
# so this scenario starts its off-loading at 0.5 N m s, which this pass crosses, and stops below
# 0.2; the wheels hold the attitude meanwhile (no off-loading during a slew: the momentum a slew
# puts in the wheels is the body's, given back at its end). The calibrated flexible vehicle on four wheels,
# the ideal sensors, 1 Hz.
name: inertial_orbit_unloading
duration_s: 35096.0           # one orbit: 2 pi sqrt(a^3 / mu) for 250 x 15 000 km
step_s: 1.0
mode: lockstep
out_dir: bags
params_dir: ../config
nodes:
  recorder: {params: [recorder.yaml]}
  plant:
    params: [timing.yaml, spacecraft.yaml, orbit.yaml, plant.yaml, booms_calibrated.yaml, vehicle_calibrated.yaml,
             wheels_four.yaml, thrusters.yaml]
    overrides: {orbit: {t_periapsis_s: 1500.0}}
  adcs:
    params: [timing.yaml, spacecraft.yaml, wheels_four.yaml, orbit.yaml, adcs_inertia_calibrated.yaml, adcs.yaml,
             thrusters.yaml, modes.yaml]
    overrides: {unloading: {start_nms: 0.5, stop_nms: 0.2}}
telecommands:
  - {at_s: 1.0, command: slew, target_q_mci_to_body: [0.2618430901, -0.6321451393, 0.6737550842, 0.2790784936]}
    # (the LVLH frame at periapsis, 1500 s, turned 45 deg about pitch)
