# Calibrated MARSIS boom parameters, written by `marsis calibrate` from booms.yaml.
# Fitted (bounded least squares to Table 2): dipole: EI_nm2=500, hinge_k_about_y=213.054, hinge_k_about_z=209.509, mass_per_length=0.04, hinge_mass=0.0410167; monopole: EI_nm2=500, hinge_k_about_y=495.563, hinge_k_about_z=371.335, mass_per_length=0.04, hinge_mass=0.0296625, root_scale=4.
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
        mass_per_length_kg_m: 0.04000000034415714
        EI_nm2: 499.9999840471628
        tip_mass_kg: 0.0
        root:
          k_about_y_nm_per_rad: 926.47
          k_about_z_nm_per_rad: 206.76
          k_about_x_nm_per_rad: 10000.0
        hinge:
          k_about_y_nm_per_rad: 213.05417817613284
          z_over_y_ratio: 0.983358346442766
          k_about_x_nm_per_rad: 10000.0
          mass_kg: 0.041016739479530745
      monopole:
        length_m: 7.0
        n_segments: 13
        elements_per_segment: 4
        tube_mean_radius_m: 0.0125
        shear_to_youngs_ratio: 0.25
        rotary_inertia: true
        mass_per_length_kg_m: 0.04000000599804002
        EI_nm2: 499.999785121285
        tip_mass_kg: 0.0
        root:
          k_about_y_nm_per_rad: 3705.8754232061774
          k_about_z_nm_per_rad: 827.0389785984535
          k_about_x_nm_per_rad: 10000.0
        hinge:
          k_about_y_nm_per_rad: 495.56316199100695
          z_over_y_ratio: 0.7493198452461769
          k_about_x_nm_per_rad: 10000.0
          mass_kg: 0.029662504991262485
