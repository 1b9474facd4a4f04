# MARSIS boom structural parameters. Version 1 (nominal, before calibration).
# Boom axes: x root->tip, y/z transverse. k_about_y resists rotation about y (deflection along z).
# SI units. Sources and reasoning for every value:
#  [P]  the paper (Mettler, Quadrelli et al., JGCD): segment count, root springs, splice ratio.
#  [M]  public mission descriptions of MARSIS: 2 x 20 m dipole + 7 m monopole, glass-fibre
#       collapsible tubes of ~25 mm diameter, 12-17 kg for the whole instrument.
#  [A]  our assumption, stated here; [F] a value the calibration (marsis calibrate) fits.
/**:
  ros__parameters:
    booms:
      dipole:
        length_m: 20.0                 # [P][M] each of the two dipole booms
        n_segments: 13                 # [P] chain of 13 hinged segments
        elements_per_segment: 4        # mesh: 52 beam elements per boom (converged, see tests)
        # [M][A] 25 mm glass-fibre tube, mean radius 12.5 mm. Thin-tube relations give EA and GJ
        # from EI (EA = 2 EI / r^2, GJ = 2 (G/E) EI); G/E = 0.25 for a glass/epoxy laminate
        # with +/-45 degree plies.
        tube_mean_radius_m: 0.0125
        shear_to_youngs_ratio: 0.25
        rotary_inertia: true
        # [M][A][F] mass per length of tube and antenna conductor: a 0.3 mm glass-fibre wall alone is
        # 0.045 kg/m; 47 m of boom in a 12-17 kg instrument allows up to ~0.25 kg/m.
        mass_per_length_kg_m: 0.15
        # [F] bending stiffness of the tube between splices, both planes (round tube). For scale:
        # a 25 mm tube with a 0.5 mm wall of E = 20 GPa has EI = 61 N m^2, with 1 mm of 40 GPa 245.
        EI_nm2: 300.0
        tip_mass_kg: 0.0               # [A] no tip mass
        root:                          # [P] water-tank tests of the 20 m boom
          k_about_y_nm_per_rad: 926.47 # K_ry
          k_about_z_nm_per_rad: 206.76 # K_rz
          k_about_x_nm_per_rad: 1.0e+4 # [A] torsion of the root latch: stiff
        hinge:
          k_about_y_nm_per_rad: 3000.0 # [F] free parameter of the paper, tuned to the tests
          z_over_y_ratio: 2.6          # [P] splices 2.6 times stiffer in z than in y
          k_about_x_nm_per_rad: 1.0e+4 # [A] torsion through a splice: stiff
          mass_kg: 0.02                # [A][F] fold hinge + latch hardware lumped at each splice
      monopole:
        length_m: 7.0                  # [P][M]
        n_segments: 13                 # [P]
        elements_per_segment: 4
        tube_mean_radius_m: 0.0125     # [M][A] same tube as the dipole
        shear_to_youngs_ratio: 0.25
        rotary_inertia: true
        mass_per_length_kg_m: 0.15     # [A][F]
        EI_nm2: 300.0                  # [F]
        tip_mass_kg: 0.0
        root:                          # [A] the same root latch as the dipole (paper gives only the 20 m boom's)
          k_about_y_nm_per_rad: 926.47
          k_about_z_nm_per_rad: 206.76
          k_about_x_nm_per_rad: 1.0e+4
        hinge:
          k_about_y_nm_per_rad: 3000.0 # [F]
          z_over_y_ratio: 2.6          # [P]
          k_about_x_nm_per_rad: 1.0e+4 # [A]
          mass_kg: 0.02                # [A][F]
