# The sensors the flight software reads, as flown on Mars Express (the simulator's models,
# marsis_sim.sensors). Version 1. SI units: rad, s.
# Sources:
#  [L] M. Lauer, L. Jauregui, S. Kielbassa (ESA/ESOC), "Operational experience with autonomous
#      star trackers on ESA interplanetary spacecraft", 20th ISSFD, 2007 (NTRS 20080012650): Mars
#      Express, Rosetta and Venus Express share their AOCS; "the attitude is estimated on board using
#      star and rate sensors"; a redundant set of autonomous star trackers.
#  [B] ESA/ESOC, "Contingency operations during failure of inertial attitude acquisition due to star
#      tracker blinding for three-axes-stabilized interplanetary spacecraft", 2007 (NTRS 20080012644):
#      "a redundant set of ring laser gyroscopes".
#  [A] our assumption, stated with the figure: a navigation-grade ring laser gyro of the class flown.
#  [F] NASA/GSFC Mars Fact Sheet (nssdc.gsfc.nasa.gov/planetary/factsheet/marsfact.html).
sensors:
  ros__parameters:
    environment:                                  # what the sensors see besides the spacecraft
      sun_solar_longitude_deg: 90.0               # [A] the Sun's areocentric longitude Ls, not the epoch's
                                                  # (no ephemeris here): it puts the Sun 61 deg out of orbit.yaml's
                                                  # orbit plane (beta angle -61 deg), clear of the zenith trackers'
                                                  # fields as an attitude plan keeps it; at Ls 0 (beta 0) each
                                                  # tracker would face the Sun for half of the paper's 100 s
      mars_obliquity_deg: 25.19                   # [F] the tilt of Mars's equator (MCI X-Y) to its orbit
    topics:
      attitude: /marsis/attitude                  # the truth the sensors measure
      orbit: /marsis/orbit
      gyro: /marsis/sensors/gyro                  # sensor_msgs/Imu, one per gyro sample
      frame: /marsis/sensors/frame                # marsis_msgs/SensorFrame, one per step
    gyros:
      axes_body: [1.0, 0.0, 0.0,  0.0, 1.0, 0.0,  0.0, 0.0, 1.0]   # [A] one along each body axis ([B]: a set of three)
      sample_rate_hz: 10.0                        # [A] the control loop's rate
      angle_random_walk_rad_sqrt_s: 1.45e-6       # [A] 0.005 deg/sqrt(h)
      rate_random_walk_rad_s_sqrt_s: 1.0e-10      # [A]
      bias_instability_rad_s: 2.4e-8              # [A] 0.005 deg/h, a Gauss-Markov bias
      bias_correlation_s: 300.0                   # [A]
      initial_bias_rad_s: [2.4e-7, -1.5e-7, 1.0e-7]   # [A] up to 0.05 deg/h at switch-on
      scale_factor_error: [1.0e-5, -8.0e-6, 5.0e-6]   # [A] 10 ppm
      misalignment_rad: [1.0e-4, -5.0e-5,  -8.0e-5, 6.0e-5,  4.0e-5, 1.0e-4]   # [A] up to 20 arcsec per axis
      quantization_rad: 1.0e-6                    # [A] one pulse, 0.2 arcsec
      seed: 1
    star_trackers:
      str_a:
        boresight_body: [0.5, -0.8660254037844386, 0.0]   # [A] 30 deg off zenith (body -Y) towards +X, away from Mars
        roll_deg: 0.0                             # [A]
        noise_cross_boresight_rad: 1.5e-5         # [A] 3 arcsec, 1 sigma, about each transverse axis
        noise_about_boresight_rad: 1.2e-4         # [A] 25 arcsec: a tracker sees its roll some 8 times worse
        bias_rad: [1.0e-5, -8.0e-6, 3.0e-5]       # [A] mounting misalignment, after calibration
        low_frequency_rad: [5.0e-6, 5.0e-6, 2.0e-5]   # [A] thermo-elastic, over the orbit
        low_frequency_period_s: 24000.0           # [A] about the 6.7 h orbit
        update_rate_hz: 2.0                       # [L] star measurements to the AOCS at 2 Hz
        latency_s: 0.25                           # [A] half a period from the exposure to the AOCS
        sun_exclusion_deg: 30.0                   # [A]
        mars_exclusion_margin_deg: 5.0            # [A] the limb's glare beyond the field's edge
        half_field_of_view_deg: 8.2               # [A] a 16.4 deg square field's half width
        blinded_from_s: 0.0                       # no valid measurement from ... (a scenario's overrides:
        blinded_until_s: 0.0                      # flown_blinded_tracker); equal: never blinded
        seed: 11
      str_b:
        boresight_body: [-0.5, -0.8660254037844386, 0.0]  # [A] its mirror image about the Y-Z plane
        roll_deg: 90.0                            # [A]
        noise_cross_boresight_rad: 1.5e-5
        noise_about_boresight_rad: 1.2e-4
        bias_rad: [-6.0e-6, 1.2e-5, -2.0e-5]
        low_frequency_rad: [5.0e-6, 5.0e-6, 2.0e-5]
        low_frequency_period_s: 24000.0
        update_rate_hz: 2.0
        latency_s: 0.25
        sun_exclusion_deg: 30.0
        mars_exclusion_margin_deg: 5.0
        half_field_of_view_deg: 8.2
        blinded_from_s: 0.0
        blinded_until_s: 0.0
        seed: 12
    sun_sensors:                                  # [A] two coarse heads (the safe mode's Sun acquisition)
      css_plus_x:
        boresight_body: [1.0, 0.0, 0.0]           # [A] along +X, the dipoles' axis
        half_field_of_view_deg: 70.0              # [A]
        noise_rad: 0.01                           # [A] about 0.6 deg, 1 sigma per axis
        update_rate_hz: 2.0                       # [A]
        seed: 21
      css_minus_x:
        boresight_body: [-1.0, 0.0, 0.0]          # [A] its back-to-back twin
        half_field_of_view_deg: 70.0
        noise_rad: 0.01
        update_rate_hz: 2.0
        seed: 22
