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
table3_control_gains:
  roll:  {kp_nm_per_rad: 170.28, kd_nms_per_rad: 395.82}
  pitch: {kp_nm_per_rad: 170.28, kd_nms_per_rad: 395.82}
  yaw:   {kp_nm_per_rad: 47.300, kd_nms_per_rad: 109.95}
table4_closed_loop_pole_hz: 0.059197   # mode 7, the rigid-body closed-loop pole used to derive J
