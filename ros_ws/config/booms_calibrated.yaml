# Calibrated MARSIS boom parameters, written by `marsis calibrate` from booms.yaml.
# Fitted (bounded least squares to Table 2): dipole: EI_nm2=500, hinge_k_about_y=352.147, hinge_k_about_z=377.197, mass_per_length=0.08; monopole: EI_nm2=199.156, hinge_k_about_y=2432.08, hinge_k_about_z=836.366, mass_per_length=0.08, root_scale=4.
# RMS relative error over 20 modes: dipole 16.35%, monopole 17.94%. Every other value and its source: see booms.yaml.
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
        mass_per_length_kg_m: 0.08000000000000002
        EI_nm2: 499.9999999999994
        tip_mass_kg: 0.0
        root:
          k_about_y_nm_per_rad: 926.47
          k_about_z_nm_per_rad: 206.76
          k_about_x_nm_per_rad: 10000.0
        hinge:
          k_about_y_nm_per_rad: 352.1469268076998
          z_over_y_ratio: 1.071135368934036
          k_about_x_nm_per_rad: 10000.0
      monopole:
        length_m: 7.0
        n_segments: 13
        elements_per_segment: 4
        tube_mean_radius_m: 0.0125
        shear_to_youngs_ratio: 0.25
        rotary_inertia: true
        mass_per_length_kg_m: 0.08000000001394414
        EI_nm2: 199.15638945900446
        tip_mass_kg: 0.0
        root:
          k_about_y_nm_per_rad: 3705.8799999999947
          k_about_z_nm_per_rad: 827.0399999999988
          k_about_x_nm_per_rad: 10000.0
        hinge:
          k_about_y_nm_per_rad: 2432.0829920154742
          z_over_y_ratio: 0.3438885860465864
          k_about_x_nm_per_rad: 10000.0
