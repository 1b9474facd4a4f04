# Curated domain mutations for `make mutate`: bugs that generic operators do not make (signs,
# factors, frames, quaternion order, step indices, time stamps). Each is applied alone to a
# copy of the tree; the suite named by `tests` must fail. `find` must occur exactly once in
# `file`. `checks` says what physics the killing test holds.
# tests: fast = the suite without node processes (-m "not integration"); integration = the
# tests that launch nodes (only for node and recorder code).
mutations:
  # ---- gravity gradient and orbit ------------------------------------------------------
  - id: gg_factor_3
    file: src/marsis_sim/marsis_sim/physics/orbit.py
    find: "k = 3.0 * mu / (r2 * r)"
    replace: "k = 2.0 * mu / (r2 * r)"
    checks: gravity-gradient torque closed form; pitch libration frequency n sqrt(3 (Jx - Jy) / Jz)
  - id: gg_sign
    file: src/marsis_sim/marsis_sim/physics/orbit.py
    find: "k = 3.0 * mu / (r2 * r)"
    replace: "k = -3.0 * mu / (r2 * r)"
    checks: gravity gradient is restoring about pitch when the nadir axis has the least inertia
  - id: gg_off_in_plant
    file: src/marsis_sim/marsis_sim/physics/plant_model.py
    find: "        if self.gravity_gradient:\n"
    replace: "        if False:\n"
    checks: the plant's pitch libration in a circular orbit
  - id: gg_position_time
    file: src/marsis_sim/marsis_sim/physics/plant_model.py
    find: "gravity_gradient_torque_q(self.mu, self.orbit.position_mci(t), q_mci_to_body,"
    replace: "gravity_gradient_torque_q(self.mu, self.orbit.position_mci(0.0), q_mci_to_body,"
    checks: libration over a fraction of an orbit against the independent solve_ivp model
  - id: lvlh_accel_sign
    file: src/marsis_sim/marsis_sim/physics/orbit.py
    find: "nu_ddot = -2.0 * self.h * r_dot / r**3"
    replace: "nu_ddot = 2.0 * self.h * r_dot / r**3"
    checks: LVLH angular acceleration against a finite difference of the rate
  - id: kepler_epoch_sign
    file: src/marsis_sim/marsis_sim/physics/orbit.py
    find: "M = (self.n * (t - self.p.t_periapsis_s) + math.pi)"
    replace: "M = (self.n * (t + self.p.t_periapsis_s) + math.pi)"
    checks: periapsis at t_periapsis_s (radius minimum, zero radial rate)
  - id: lvlh_frame_turn
    file: src/marsis_sim/marsis_sim/physics/orbit.py
    find: "axis_angle([0, 0, 1], 0.5 * np.pi)"
    replace: "axis_angle([0, 0, 1], -0.5 * np.pi)"
    checks: LVLH y axis to nadir, x along-track
  # ---- rigid-body and flexible dynamics ---------------------------------------------------
  - id: rigid_wheel_reaction_sign
    file: src/marsis_sim/marsis_sim/physics/spacecraft.py
    find: "om_dot = self.J_eff_inv @ (-cross3(om, H) - A @ u_motor_nm + tau_ext_body_nm)"
    replace: "om_dot = self.J_eff_inv @ (-cross3(om, H) + A @ u_motor_nm + tau_ext_body_nm)"
    checks: the rigid plant against independently written Euler equations (solve_ivp); momentum exchange
  - id: rigid_gyro_sign
    file: src/marsis_sim/marsis_sim/physics/spacecraft.py
    find: "om_dot = self.J_eff_inv @ (-cross3(om, H) - A @ u_motor_nm + tau_ext_body_nm)"
    replace: "om_dot = self.J_eff_inv @ (cross3(om, H) - A @ u_motor_nm + tau_ext_body_nm)"
    checks: torque-free precession closed form; conservation of inertial angular momentum
  - id: rigid_quaternion_order
    file: src/marsis_sim/marsis_sim/physics/spacecraft.py
    find: "q_dot = 0.5 * qmul(q, np.array([om[0], om[1], om[2], 0.0]))"
    replace: "q_dot = 0.5 * qmul(np.array([om[0], om[1], om[2], 0.0]), q)"
    checks: body-rate kinematics (rate in body axes) against the independent model
  - id: rigid_stage_time
    file: src/marsis_sim/marsis_sim/physics/spacecraft.py
    find: "k2 = f(x2, u_motor_nm, tau_ext(t + 0.5 * dt, x2))"
    replace: "k2 = f(x2, u_motor_nm, tau_ext(t, x2))"
    checks: a time-varying external torque against solve_ivp (fourth order in time)
  - id: wheel_relative_speed
    file: src/marsis_sim/marsis_sim/physics/batch.py
    find: "    return h / Js - At_om"
    replace: "    return h / Js + At_om"
    checks: wheel speed relative to a rotating bus (the rigid and the flexible plant share it)
  - id: flex_wheel_reaction_sign
    file: src/marsis_sim/marsis_sim/physics/vehicle/dynamics.py
    find: "return (w2 * H1 - w1 * H2 - u0 + e0, w0 * H2 - w2 * H0 - u1 + e1,"
    replace: "return (w2 * H1 - w1 * H2 + u0 + e0, w0 * H2 - w2 * H0 - u1 + e1,"
    checks: roll wheel torque reacts on the bus (flexible plant against its derivatives / DOP853)
  - id: flex_gyro_sign
    file: src/marsis_sim/marsis_sim/physics/vehicle/dynamics.py
    find: "w1 * H0 - w0 * H1 - u2 + e2)"
    replace: "w0 * H1 - w1 * H0 - u2 + e2)"
    checks: conservation of inertial angular momentum of the tumbling flexible vehicle
  - id: flex_stage_time
    file: src/marsis_sim/marsis_sim/physics/vehicle/dynamics.py
    find: "fc = torque(rc, h, t + h, qc)"
    replace: "fc = torque(rc, h, t + hh, qc)"
    checks: a time-varying external torque on the flexible plant against solve_ivp
  - id: flex_stage_quaternion
    file: src/marsis_sim/marsis_sim/physics/vehicle/dynamics.py
    find: "fa = torque(ra, hh, t + hh, qa)"
    replace: "fa = torque(ra, hh, t + hh, q0)"
    checks: an attitude-dependent external torque on the flexible plant against solve_ivp
  - id: flex_modal_damping
    file: src/marsis_sim/marsis_sim/physics/vehicle/dynamics.py
    find: "self.C_diag = 2 * self.zeta * lam"
    replace: "self.C_diag = self.zeta * lam"
    checks: the open-loop bus oscillation decays at its damping ratio
  - id: flex_coupling_momentum
    file: src/marsis_sim/marsis_sim/physics/vehicle/dynamics.py
    find: "self.Hz[:, 3 + n:] = self.L.T"
    replace: "self.Hz[:, 3 + n:] = 0.0"
    checks: momentum of the booms' vibration in the bus's gyroscopic torque (conservation)
  - id: etdrk4_weight
    file: src/marsis_sim/marsis_sim/physics/vehicle/dynamics.py
    find: "P = h * np.hstack([p1 - 3 * p2 + 4 * p3, 2 * (p2 - 2 * p3), 4 * p3 - p2])"
    replace: "P = h * np.hstack([p1 - 3 * p2 + 4 * p3, 2 * (p2 - 2 * p3), 4 * p3 + p2])"
    checks: ETDRK4 against DOP853 and its convergence order
  - id: modal_mass_recoil_sign
    file: src/marsis_sim/marsis_sim/physics/vehicle/model.py
    find: "return np.eye(self.n_modes) - Lu @ Lu.T / self.mass_kg"
    replace: "return np.eye(self.n_modes) + Lu @ Lu.T / self.mass_kg"
    checks: hybrid free-free frequencies against the independent full assembly
  - id: tip_frame_transposed
    file: src/marsis_sim/marsis_sim/physics/vehicle/model.py
    find: "T[3 * i:3 * i + 3, b.index] = b.mount.C_boom_to_body @ b.tip_shape"
    replace: "T[3 * i:3 * i + 3, b.index] = b.mount.C_boom_to_body.T @ b.tip_shape"
    checks: boom tip deflection in body axes (the dipole tips move along body X/Z under pitch)
  # ---- plant model ------------------------------------------------------------------------
  - id: wheel_route_sign
    file: src/marsis_sim/marsis_sim/physics/batch.py
    find: "return u if d_wheels is None else u - rows_dot(A_pinv, np.asarray(d_wheels, dtype=float))"
    replace: "return u if d_wheels is None else u + rows_dot(A_pinv, np.asarray(d_wheels, dtype=float))"
    checks: a disturbance routed through the wheels is the torque on the bus it names
  - id: plant_momentum_limit_sign
    file: src/marsis_sim/marsis_sim/physics/batch.py
    find: "lo = np.minimum((-h_max - h_rel) / dt, 0.0)"
    replace: "lo = np.minimum((-h_max + h_rel) / dt, 0.0)"
    checks: the plant's wheel momentum limit in both directions
  - id: outputs_lvlh_rate_sign
    file: src/marsis_sim/marsis_sim/physics/batch.py
    find: "return omega - np.stack([n * r20, n * r21, n * r22], axis=1)"
    replace: "return omega + np.stack([n * r20, n * r21, n * r22], axis=1)"
    checks: the body rate relative to LVLH is zero at nadir hold
  - id: outputs_pitch_sign
    file: src/marsis_sim/marsis_sim/physics/frames.py
    find: "pitch = math.atan2(-2 * (x * y - z * w)"
    replace: "pitch = math.atan2(2 * (x * y - z * w)"
    checks: the Z-X-Y Euler angles the plant publishes (frames.euler_zxy) against their construction
  - id: initial_attitude_order
    file: src/marsis_sim/marsis_sim/physics/plant_model.py
    find: "q_mb = qmul(orb.q_mci_to_lvlh, q_lb)"
    replace: "q_mb = qmul(q_lb, orb.q_mci_to_lvlh)"
    checks: an initial Euler attitude relative to LVLH is published back unchanged
  - id: disturbance_midpoint
    file: src/marsis_sim/marsis_sim/physics/disturbance.py
    find: "return sec + nanosec * 1e-9 + 0.5 * dt"
    replace: "return sec + nanosec * 1e-9"
    checks: the disturbance over a step is the profile at mid-step, from its definition (the paper's doublet has its edges on the step grid, so it cannot tell)
  # ---- flight software --------------------------------------------------------------------
  - id: adcs_derivative_sign
    file: src/marsis_adcs/marsis_adcs/control_law.py
    find: "tau = [kp[i] * e_vec[i] + kd[i] * rate_err[i] for i in range(3)]"
    replace: "tau = [kp[i] * e_vec[i] - kd[i] * rate_err[i] for i in range(3)]"
    checks: the closed loop against the independent linear loop J s^2 + Kd s + Kp
  - id: adcs_feedforward_sign
    file: src/marsis_adcs/marsis_adcs/control_law.py
    find: "tau = [tau[i] + ndot * (J[i][0] * z_body[0]"
    replace: "tau = [tau[i] - ndot * (J[i][0] * z_body[0]"
    checks: eq. 28's feedforward J alpha_cmd
  - id: adcs_error_short_way
    file: src/marsis_adcs/marsis_adcs/attitude.py
    find: "        if w < 0.0:\n            x, y, z, w = -x, -y, -z, -w\n"
    replace: "\n"
    checks: the eigenaxis error takes the shorter way round (one spacecraft)
  - id: adcs_error_short_way_batch
    file: src/marsis_adcs/marsis_adcs/attitude.py
    find: "    neg = w < 0.0\n"
    replace: "    neg = w < -2.0\n"
    checks: the eigenaxis error takes the shorter way round (a campaign's batch of cases)
  - id: adcs_rate_command_frame
    file: src/marsis_adcs/marsis_adcs/control_law.py
    find: "z_body = rotate_to_body(q, (0.0, 0.0, 1.0))"
    replace: "z_body = (0.0, 0.0, 1.0)"
    checks: the commanded LVLH rate seen in the current body axes (off-nominal attitude)
  - id: allocation_sign
    file: src/marsis_adcs/marsis_adcs/allocation.py
    find: "return [-(row[0] * tau[0] + row[1] * tau[1] + row[2] * tau[2]) for row in P]"
    replace: "return [(row[0] * tau[0] + row[1] * tau[1] + row[2] * tau[2]) for row in P]"
    checks: a motor torque u applies -u a to the bus; the closed loop against the linear loop
  - id: allocation_momentum_bound
    file: src/marsis_adcs/marsis_adcs/allocation.py
    find: "hi = [min(t_max, max((h_max - x) / dt_s, 0.0)) for x in hw]"
    replace: "hi = [min(t_max, max((h_max + x) / dt_s, 0.0)) for x in hw]"
    checks: allocation keeps every wheel within its momentum limit
  # ---- nodes and recorder (integration tests) -------------------------------------------
  - id: plant_files_command_under_own_step
    file: src/marsis_sim/marsis_sim/nodes/plant_node.py
    find: "        if msg.step > self.k:\n"
    replace: "        if False:\n"
    checks: a command answering the wrong step is never applied, and is told (the step it named)
    tests: integration
    select: "wrong_step"
  - id: recorder_sequence_zero
    file: src/marsis_sim/marsis_sim/bag/writer.py
    find: "sequence=t.count - 1))"
    replace: "sequence=0))"
    checks: MCAP sequence numbers count each channel's messages
    tests: integration
    select: "sequences"
  - id: recorder_wall_clock
    file: src/marsis_sim/marsis_sim/nodes/recorder_node.py
    find: "self.bag.write(topic, data, log_ns, time.time_ns())"
    replace: "self.bag.write(topic, data, self.get_clock().now().nanoseconds, time.time_ns())"
    checks: log times are each message's simulation time (its stamp), not the recorder's clock
    tests: integration
    select: "sequences"
  - id: recorder_progress_every_topic
    file: src/marsis_sim/marsis_sim/nodes/recorder_node.py
    find: "        if topic == self.progress_topic:\n"
    replace: "        if True:\n"
    checks: flow control counts the progress topic only (window exercised)
    tests: integration
    select: "flow_control"
