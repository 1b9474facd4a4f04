# The reaction wheels as Mars Express flew them: four wheels, so that the loss of any one
# leaves three that still span every axis. Version 1. SI units. Read after spacecraft.yaml by
# the plant and by the flight software (the same file), replacing the paper's three wheels
# along the principal axes; each wheel's spin inertia and limits stay spacecraft.yaml's
# (the paper's 0.2 kg m^2, 10 N m s and the 1 N m assumption).
# Sources:
#  [E] ESA, Mars Express spacecraft pages (sci.esa.int/mars-express): four reaction wheels for
#      attitude control, unloaded by the thrusters.
#  [A] our assumption, stated with the figure.
# Geometry [A]: the spin axes along four alternate vertices of a cube (a regular tetrahedron),
# (+1 +1 +1), (+1 -1 -1), (-1 +1 -1), (-1 -1 +1) over sqrt(3): every axis gets the same share
# of all four wheels (a torque of 1 N m about any body axis needs 0.43 N m from each wheel),
# and any three of them still span the three axes (the remaining set's smallest singular value
# is half the four's).
/**:
  ros__parameters:
    wheels:
      names: [rw_1, rw_2, rw_3, rw_4]
      axes_body: [0.5773502691896258, 0.5773502691896258, 0.5773502691896258,
                  0.5773502691896258, -0.5773502691896258, -0.5773502691896258,
                  -0.5773502691896258, 0.5773502691896258, -0.5773502691896258,
                  -0.5773502691896258, -0.5773502691896258, 0.5773502691896258]
plant:
  ros__parameters:
    plant:
      initial:
        wheel_speed_rad_s: [0.0, 0.0, 0.0, 0.0]
