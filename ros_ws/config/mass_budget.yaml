# Mass budget of the Mars Express bus at the MARSIS phase (booms deployed in Mars orbit, 2005;
# lander released). Version 1. The bus's mass, centre of mass and inertia are computed from
# these items (`marsis budget --write` writes them into vehicle.yaml, the `predictive` set, and,
# with the pitch inertia fitted, vehicle_calibrated.yaml); the MARSIS booms are the flexible
# model, not items here. The reaction wheels are not items of their own: their mass is in the
# platform's (a uniform box), and their rotors count as locked (their 0.2 kg m^2 spin inertia
# each, [P], not added apart: under 0.2 % of every moment of the bus).
# Body axes: X roll (the dipoles, along the flight direction), Y yaw (nadir, the monopole),
# Z pitch (orbit normal); origin at the centre of the bus box. SI units.
# Sources:
#  [J] NASA/JPL, Mars Express spacecraft summary (mars.jpl.nasa.gov/express/mission/sc_summary.html):
#      body 1.5 x 1.8 x 1.4 m; spacecraft bus 439 kg; orbiter payload 116 kg; lander 60 kg;
#      propellant 427 kg; launch 1042 kg; solar panels 11.4 m^2 in all.
#  [E] ESA, Mars Express engineering (sci.esa.int/web/mars-express/31034-engineering): a 1.6 m
#      high-gain antenna dish on one face; two propellant tanks of 267 l each; "by the time Mars
#      Express gets to its final orbit, most of the propellant is used up"; the solar panels on
#      a drive mechanism (they turn about the wing axis).
#  [A] our assumption, stated with the item.
# Shapes and their own inertia about the item's centre, in body axes:
#  box {size_m: [a, b, c]}: m/12 (b^2 + c^2), m/12 (a^2 + c^2), m/12 (a^2 + b^2)
#  plate {size_m: [a, b, c]}: a box (one size small)
#  disc {radius_m, axis}: m r^2 / 2 about its axis, m r^2 / 4 about the others
#  point {}: none (the parallel-axis term only)
items:
  solar_wing_plus_z:
    mass_kg: 14.25          # [A] 2.5 kg/m^2 (rigid GaAs panels on a honeycomb substrate) x 5.7 m^2 [J]
    shape: plate
    size_m: [1.425, 0.03, 4.0]   # [A] 5.7 m^2 [J] as 4.0 m along the wing axis x 1.425 m
    center_m: [0.0, 0.0, 3.2]    # [A] wings along +/-Z (they turn about the orbit normal to follow
                                 # the Sun, across the dipoles' X), inner edge 0.3 m off the 1.8 m face
  solar_wing_minus_z:
    mass_kg: 14.25
    shape: plate
    size_m: [1.425, 0.03, 4.0]
    center_m: [0.0, 0.0, -3.2]
  high_gain_antenna:
    mass_kg: 10.0           # [A] a 1.6 m [E] carbon-fibre reflector with its feed
    shape: disc
    radius_m: 0.8           # [E] 1.6 m diameter
    axis: [0.0, -1.0, 0.0]  # [A] on the zenith face, looking away from Mars during the MARSIS passes
    center_m: [0.0, -0.9, 0.0]
  platform:
    # [J] the spacecraft bus (439 kg) less the wings and the antenna above, which it includes;
    # [A] spread uniformly through the 1.5 x 1.4 x 1.8 m box (structure, tanks, electronics)
    mass_kg: 400.5
    shape: box
    size_m: [1.5, 1.4, 1.8]
    center_m: [0.0, 0.0, 0.0]
  payload:
    mass_kg: 116.0          # [J] the orbiter's instruments (MARSIS's electronics included)
    shape: box
    size_m: [1.3, 1.2, 1.6]  # [A] inside the box, on the nadir half of it
    center_m: [0.0, 0.1, 0.0]
  fuel:
    mass_kg: 38.0           # [A] of the 427 kg [J], 100 kg left by 2005 (after orbit insertion and
                            # the orbit changes, [E]); MMH : NTO = 1 : 1.65 by mass
    shape: point            # [A] a liquid in a part-filled tank does not turn with it
    center_m: [0.35, 0.0, 0.0]   # [A] the two tanks side by side across the box centre
  oxidiser:
    mass_kg: 62.0
    shape: point
    center_m: [-0.35, 0.0, 0.0]
