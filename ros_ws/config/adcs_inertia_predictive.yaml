# The flight software's model of the `predictive` vehicle: written by `marsis budget --write`
# from the same bus and booms the plant builds (vehicle*.yaml, booms_calibrated.yaml); do not edit.
# Inertia of the undeformed vehicle (bus + booms, wheels locked) about its centre of mass [kg m^2]:
# what the feed-forward of the nadir hold assumes. A scenario gives it to the adcs node after
# spacecraft.yaml; the launcher refuses a flexible run whose plant set is not `model_set`.
/**:
  ros__parameters:
    spacecraft:
      model_set: predictive
      inertia_kgm2: [566.470098, -0.067271, 0.000000,
                     -0.067271, 954.049935, 0.000000,
                     0.000000, 0.000000, 591.876405]
      mass_kg: 658.220258
