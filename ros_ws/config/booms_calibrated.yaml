# Calibrated MARSIS boom parameters, written by `marsis calibrate` from booms.yaml.
# Fitted (bounded least squares to Table 2): dipole: EI_nm2=500, hinge_k_about_y=213.028, hinge_k_about_z=209.479, mass_per_length=0.04, hinge_mass=0.0410091; monopole: EI_nm2=500, hinge_k_about_y=495.676, hinge_k_about_z=371.418, mass_per_length=0.04, hinge_mass=0.02967, root_scale=4.
# RMS relative error over 20 modes: dipole 6.14%, monopole 6.27%. Every other value and its source: see booms.yaml.
/**:
  ros__parameters:
    booms:
      dipole:
        length_m: 20.0
        n_segments: 13
        elements_per_segment: 4
        tube_mean_radius_m: 0.0125
        shear_to_youngs_ratio: 0.25
        rotary_inertia: true
        mass_per_length_kg_m: 0.04000000205239448
        EI_nm2: 499.99969954802197
        tip_mass_kg: 0.0
        root:
          k_about_y_nm_per_rad: 926.47
          k_about_z_nm_per_rad: 206.76
          k_about_x_nm_per_rad: 10000.0
        hinge:
          k_about_y_nm_per_rad: 213.02773846198232
          z_over_y_ratio: 0.9833394484137612
          k_about_x_nm_per_rad: 10000.0
          mass_kg: 0.041009116174042064
      monopole:
        length_m: 7.0
        n_segments: 13
        elements_per_segment: 4
        tube_mean_radius_m: 0.0125
        shear_to_youngs_ratio: 0.25
        rotary_inertia: true
        mass_per_length_kg_m: 0.04000000502501111
        EI_nm2: 499.9998496842866
        tip_mass_kg: 0.0
        root:
          k_about_y_nm_per_rad: 3705.879900237571
          k_about_z_nm_per_rad: 827.039977736052
          k_about_x_nm_per_rad: 10000.0
        hinge:
          k_about_y_nm_per_rad: 495.67582077850693
          z_over_y_ratio: 0.7493156551484347
          k_about_x_nm_per_rad: 10000.0
          mass_kg: 0.029669965447876933
