# Mars Express bus and reaction wheels, shared by the plant (truth) and the ADCS (its model).
# Version 1. Units SI. Body axes: X roll, Y yaw (nadir, monopole), Z pitch (orbit normal).
/**:
  ros__parameters:
    spacecraft:
      # Principal inertia about the centre of mass [kg m^2], row-major 3x3, wheels included.
      # The paper does not print it. Its Table 3 gains have Kd/Kp = 2.3245 s on every axis,
      # i.e. one design (wn, zeta) with J_axis = Kp_axis / wn^2, and its Table 4 lists a
      # closed-loop rigid-body pole at 0.059197 Hz: wn = 2 pi 0.059197 = 0.371946 rad/s gives
      # J_roll = J_pitch = 170.28 / wn^2 = 1230.86, J_yaw = 47.300 / wn^2 = 341.91 (zeta = 0.432).
      inertia_kgm2: [1230.86, 0.0, 0.0,
                     0.0, 341.91, 0.0,
                     0.0, 0.0, 1230.86]
      # Mass [kg]: Mars Express launch mass 1223 kg less the ~70 kg Beagle 2 lander and the
      # propellant burnt at Mars orbit insertion; ~1000 kg is used (only the flexible-coupling
      # model uses it; the rigid rotational dynamics do not).
      mass_kg: 1000.0
    wheels:
      names: [roll, yaw, pitch]
      # Spin axes in body axes, 3 values per wheel (3 along the principal axes, as in the paper).
      axes_body: [1.0, 0.0, 0.0,
                  0.0, 1.0, 0.0,
                  0.0, 0.0, 1.0]
      spin_inertia_kgm2: 0.2     # paper: "the spin inertia of each wheel is 0.2 kg m^2"
      max_momentum_nms: 10.0     # paper: "maximum momentum storage ... 10 Nms"
      # Motor torque limit [N m]: not in the paper. It must exceed the 0.33 N m doublet that
      # the pitch wheel produces plus the control torque; 1.0 N m is a large-wheel class value.
      max_torque_nm: 1.0
