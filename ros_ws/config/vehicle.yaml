# The integrated Mars Express vehicle: bus, boom mounts and structural options. Version 1.
# Parameter set `physical` (the default): physically plausible values, with the bus inertia
# derived from what was measured in test. SI units; body axes X roll, Y yaw (nadir, the
# monopole), Z pitch (orbit normal). Sources:
#  [E] ESA public figures of Mars Express: bus 1.5 x 1.8 x 1.4 m, launch mass 1223 kg.
#  [P] the paper; [T] a value derived from a test result (derivation in the comment and in
#  `marsis audit`, which recomputes it); [A] our assumption, stated.
# Boom structural parameters: booms_calibrated.yaml (the models named by `model:` below).
/**:
  ros__parameters:
    vehicle:
      set: physical
      bus:
        # [E][A] launch mass 1223 kg less the 71 kg Beagle 2 lander and about 150 kg of the
        # 427 kg of propellant burnt by Mars orbit insertion and the orbit trims.
        mass_kg: 1000.0
        com_m: [0.0, 0.0, 0.0]     # [A] bus centre of mass at its geometric centre
        # About the bus centre of mass, wheels included as locked rotors [kg m^2]:
        #  Z (pitch) [T]: places the first pitch-coupled flexible mode of the free vehicle at
        #    the 0.0835 Hz "measured with the attitude loops open" (root of f(J_zz) = 0.0835 Hz).
        #  X (roll)  [T][P]: the vehicle's rigid roll inertia equals Kp/wn^2 = 1230.86 kg m^2 of
        #    Table 3's gains with Table 4's 0.059197 Hz rigid closed-loop pole (no test constrains
        #    roll otherwise).
        #  Y (yaw)   [E][A]: the same relation gives 341.91 kg m^2 for the whole vehicle, less than
        #    the two 20 m dipoles alone carry about Y (about 380 kg m^2): impossible. A uniform
        #    1000 kg box of 1.5 x 1.4 m about Y (350 kg m^2) plus the solar arrays' ~650 kg m^2
        #    (2 x 35 kg wings of 5.7 m centred 3.9 m out, along Z) is used: 1000 kg m^2.
        inertia_kgm2: [1217.262, 0.0, 0.0,
                       0.0, 1000.0, 0.0,
                       0.0, 0.0, 1413.874]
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
