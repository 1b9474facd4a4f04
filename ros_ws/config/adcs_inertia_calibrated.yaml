# The flight software's model of the `calibrated` vehicle: written by `marsis budget --write`
# from the same bus and booms the plant builds (vehicle*.yaml, booms_calibrated.yaml); do not edit.
# Inertia of the undeformed vehicle (bus + booms, wheels locked) about its centre of mass [kg m^2]:
# what the feed-forward of the nadir hold assumes. A scenario gives it to the adcs node after
# spacecraft.yaml; the launcher refuses a flexible run whose plant set is not `model_set`.
/**:
  ros__parameters:
    spacecraft:
      model_set: calibrated
      inertia_kgm2: [1108.619221, -0.067271, 0.000000,
                     -0.067271, 1627.219214, 0.000000,
                     0.000000, 0.000000, 1807.194807]
      mass_kg: 658.220258
