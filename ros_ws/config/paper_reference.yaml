# Published figures this project uses, copied from the paper
# "Multibody Dynamics Modeling of Segmented Booms of the Mars Express Spacecraft"
# (AAS/AIAA paper 03-0156), Tables 1-4. The one copy in the project: tests and tools read it
# from here. Frequencies in Hz.
table1_mode_coefficients:            # a_J in f_J = a_J^2 / L^2 * sqrt(EI/m)  [rad/s]
  fixed_free: [1.8751, 4.6941, 7.8547, 10.9955]
  free_free:  [4.7300, 7.8532, 10.9956, 14.1371]
table2_frequencies_hz:
  monopole: [0.46520, 0.53094, 2.8881, 3.2953, 7.9910, 9.1007, 15.413, 17.492, 24.978, 28.198,
             36.405, 40.811, 49.327, 49.637, 54.800, 63.255, 69.500, 77.556, 84.104, 91.426]
  dipole:   [0.074665, 0.080674, 0.46329, 0.49918, 1.2808, 1.3750, 2.4672, 2.6361, 3.9911, 4.2400,
             5.8032, 6.1245, 7.8385, 8.2126, 10.013, 10.411, 12.219, 12.608, 14.328, 14.677]
  integrated_spacecraft:             # modes 1-9 are the 6 rigid-body + 3 wheel-spin zeros
            [0, 0, 0, 0, 0, 0, 0, 0, 0,
             0.083576, 0.083622, 0.092160, 0.092296, 0.46538, 0.55043, 0.55049, 0.59554, 0.65555,
             0.65570, 0.88626, 0.88745, 1.6327, 1.6327, 1.8755, 1.8761, 2.6495, 2.6497, 2.8885, 3.4789]
table3_control_gains:
  roll:  {kp_nm_per_rad: 170.28, kd_nms_per_rad: 395.82}
  pitch: {kp_nm_per_rad: 170.28, kd_nms_per_rad: 395.82}
  yaw:   {kp_nm_per_rad: 47.300, kd_nms_per_rad: 109.95}
table4_closed_loop_pole_hz: 0.059197   # mode 7, the rigid-body closed-loop pole used to derive J
table4:                              # Table 4: poles of the four-mode model [Hz]
  mode:         [7, 8, 9, 10, 11, 12, 13]
  open_loop:    [0, 0, 0, 0.083576, 0.083622, 0.092160, 0.092296]
  closed_loop:  [0.059197, 0.083560, 0.083605, 0.092141, 0.092277, 1.4400, 4.2351]
  experimental: [0, 0, 0, 0.0780, 0.0810, null, null]
published_results:                   # numbers in the paper's text
  tested_boom_first_mode_hz: 0.0746  # the 20 m boom, measured
  open_loop:
    bus_oscillation_hz: 0.0835       # "measured with the attitude loops open"
    settling_to_0p002deg_peak_to_peak_s_2pct_damping: 77
  closed_loop:
    peak_pitch_deg: 0.2
    settling_after_input_end_s: 10   # to sub-arc-second stability in LVLH
    residual_oscillation_hz: 0.125
    half_amplitude_decay_s: {damping_0p05: 40, damping_0p02: 55}
    pitch_wheel_peak_speed_rpm: 475
    pitch_wheel_momentum_change_nms: 1.66
