# The integrated Mars Express vehicle: bus, boom mounts and structural options. Version 2.
# Parameter set `predictive` (the default): the bus computed from the mass budget
# (mass_budget.yaml: public masses and geometry, no frequency used to build it); the booms
# calibrated to their own tests (booms_calibrated.yaml). Why the default: it is the bus a mass
# budget allows. It meets the tested boom mode (0.0746 Hz) and the paper's time-domain figures
# as far as `marsis report` shows; it does not meet Table 4's experimental 0.078 / 0.081 Hz,
# which no bus inertia a budget allows can (vehicle_calibrated.yaml, `marsis audit`).
# SI units; body axes X roll, Y yaw (nadir, the monopole), Z pitch (orbit normal). Sources:
#  [J] NASA/JPL's and [E] ESA's public figures (see mass_budget.yaml); [P] the paper;
#  [A] our assumption, stated.
# Boom structural parameters: booms_calibrated.yaml (the models named by `model:` below).
/**:
  ros__parameters:
    vehicle:
      set: predictive
      # >>> bus: written by `marsis budget --write` (predictive); do not edit, edit mass_budget.yaml
      # the mass budget (7 items, mass_budget.yaml): no frequency used
      bus:
        mass_kg: 655.000000
        com_m: [-0.012824, 0.003969, 0.000000]
        # about the bus centre of mass [kg m^2]; the wheels' mass is in the platform item, their
        # rotors locked (mass_budget.yaml)
        inertia_kgm2: [552.908484, -0.033344, 0.000000,
                       -0.033344, 574.317093, 0.000000,
                       0.000000, 0.000000, 198.582243]
      # <<< bus
      booms:
        names: [dipole_minus_x, dipole_plus_x, monopole]
        # [E][A] The dipole roots on the two X faces of the bus (1.5 m along X), the monopole
        # root on the nadir (+Y) face (1.4 m along Y), all on the bus centre lines.
        # Boom axes: x from root to tip; z along body Z (pitch) for every boom, so that each
        # boom's `k_about_z` spring (the softer K_rz = 206.76 N m/rad of the tests) acts about
        # the pitch axis and `k_about_y` (K_ry = 926.47) about yaw for the dipoles. The paper
        # names the test axes so: "x is the roll axis, y and z the yaw and pitch axes", with
        # the boom along x. For the monopole (along Y) the same latch, mounted the same way
        # relative to the pitch axis, puts k_about_y about roll (boom y = Z x Y = -X).
        dipole_minus_x: {model: dipole, root_m: [-0.75, 0.0, 0.0], axis_body: [-1.0, 0.0, 0.0], z_axis_body: [0.0, 0.0, 1.0]}
        dipole_plus_x:  {model: dipole, root_m: [0.75, 0.0, 0.0],  axis_body: [1.0, 0.0, 0.0],  z_axis_body: [0.0, 0.0, 1.0]}
        monopole:       {model: monopole, root_m: [0.0, 0.7, 0.0], axis_body: [0.0, 1.0, 0.0], z_axis_body: [0.0, 0.0, 1.0]}
      modes_per_boom: 20             # [A] fixed-interface modes kept per boom (up to 16.4 Hz dipole, 98 Hz monopole)
      damping_ratio: 0.02            # [P] modal structural damping of the booms (the paper: 2 % and 5 %)
