# The integrated Mars Express vehicle, parameter set `calibrated`. Version 2.
# The bus of the mass budget with its pitch inertia fitted to the paper's open-loop bus
# oscillation, 0.0835 Hz ("measured with the attitude loops open", the mode its 6 s + 6 s
# doublet was designed to excite): the antisymmetric in-plane dipole mode, which the pitch
# inertia moves. The paper's scenarios (paper_*) run this set, so that they show the paper's
# dynamics. The fit needs a pitch inertia that NO arrangement of the budget's masses allows
# (the bus block below says by how much); Table 4's experimental 0.081 Hz is then 3 % off
# (`marsis audit`). The bus a mass budget allows is vehicle.yaml (`predictive`, the default of
# everything else, and of the predictive_* scenarios). Everything but the bus as vehicle.yaml.
/**:
  ros__parameters:
    vehicle:
      set: calibrated
      # >>> bus: written by `marsis budget --write` (calibrated); do not edit, edit mass_budget.yaml
      # the mass budget, its mass spread in the X-Y plane x7.120 to fit the paper's open-loop bus oscillation 0.0835 Hz (measured with the attitude loops open) (the antisymmetric XY dipole mode): pitch 198.6 -> 1413.9 kg m^2
      # NOT REALISABLE: the budget's masses allow at most 663.4 kg m^2 about pitch (everything in the box at its corners), 2.13 times less
      bus:
        mass_kg: 655.000000
        com_m: [-0.012824, 0.003969, 0.000000]
        # about the bus centre of mass [kg m^2]; the wheels' mass is in the platform item, their
        # rotors locked (mass_budget.yaml)
        inertia_kgm2: [1095.057607, -0.033344, 0.000000,
                       -0.033344, 1247.486372, 0.000000,
                       0.000000, 0.000000, 1413.900645]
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
