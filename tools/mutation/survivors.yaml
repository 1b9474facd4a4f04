# Generic (mutmut) survivors looked at one by one and found impossible or pointless to kill.
# `make mutate` prints the reason beside each; a survivor not listed here (with the same
# mutant name AND the same mutated line) is UNEXPLAINED and makes `make mutate` fail.
# kind: equivalent     - the program behaves identically for every input it accepts
#       not observable - the change is on a path no accepted input reaches
# Survivors that a test can and should see were killed by tests instead (issue #10:
# tests/test_parameter_ranges.py, test_plant_model.py, test_orbit.py, test_frames.py,
# test_rigid_dynamics.py), not listed here.
survivors:
  - mutant: "marsis_sim.physics.plant_model.xǁPlantModelǁstep__mutmut_34"
    line: "applied.flags.writeable = None"
    kind: equivalent
    why: numpy takes the truth value of the assigned object; None makes the array read-only as False does.

  - mutant: "marsis_sim.physics.plant_model.xǁPlantModelǁstep__mutmut_55"
    line: "tuple(np.asarray(disturbance_external_body_nm, ).reshape(3).tolist())"
    kind: equivalent
    why: >-
      without dtype=float an integer torque stays a Python int, and int + float arithmetic in the
      stages gives the same floats; the callers pass float arrays or message floats.

  - mutant: "marsis_sim.physics.disturbance.xǁTorqueProfileǁfrom_dict__mutmut_32"
    line: "axis = require_vector(p, \"profile.axis_body\", 3, -1.0, None)"
    kind: equivalent
    why: >-
      the axis must also be a unit vector (1e-9), which bounds every component by 1 + 1e-9;
      the mutant differs only for a component inside that 1e-9 sliver above 1.

  - mutant: "marsis_sim.physics.disturbance.xǁTorqueProfileǁfrom_dict__mutmut_42"
    line: "axis = require_vector(p, \"profile.axis_body\", 3, -2.0, 1.0)"
    kind: equivalent
    why: the unit-vector check bounds every component below by -1 - 1e-9, as for mutant 32.

  - mutant: "marsis_sim.physics.disturbance.xǁTorqueProfileǁfrom_dict__mutmut_43"
    line: "axis = require_vector(p, \"profile.axis_body\", 3, -1.0, 2.0)"
    kind: equivalent
    why: the unit-vector check bounds every component above by 1 + 1e-9, as for mutant 32.

  - mutant: "marsis_sim.physics.orbit.xǁKeplerOrbitǁposition_mci__mutmut_1"
    line: "hit = None"
    kind: equivalent
    why: >-
      the cache only saves time: it holds exactly what _position(t) returns for the same t (a
      pure function of t), so skipping it computes the same position again.

  - mutant: "marsis_sim.physics.disturbance.xǁTorqueProfileǁmagnitude__mutmut_46"
    line: "raise AssertionError(None)"
    kind: not observable
    why: >-
      unreachable: from_dict admits only the kinds handled above it, and the dataclass is
      built by from_dict everywhere; only the assertion's message changes.

  - mutant: "marsis_sim.physics.spacecraft.xǁWheelParamsǁfrom_dict__mutmut_61"
    line: "names = p.get(\"wheels\", ).get(\"names\") or [f\"rw{i}\" for i in range(axes.shape[1])]"
    kind: equivalent
    why: >-
      the default of p.get("wheels") is never used: wheels.axes_body is required (read on
      the line before), so a missing "wheels" has already been rejected.

  - mutant: "marsis_sim.physics.spacecraft.x_require_inertia__mutmut_14"
    line: "J = require_vector(p, field, length=9, hi=1e6).reshape(3, 3)"
    kind: equivalent
    why: >-
      the lower bound -1e6 is implied: a positive definite J has positive diagonal entries
      (each at most 1e6) and off-diagonal entries |J_ij| < sqrt(J_ii J_jj) <= 1e6, so no
      entry below -1e6 passes the definiteness check that follows.

  - mutant: "marsis_sim.physics.vehicle.dynamics.xǁFlexibleSpacecraftǁ__post_init____mutmut_21"
    line: "self.eta_dot_slice = slice(7 + self.N + self.n, None)"
    kind: equivalent
    why: the modal rates are the last n entries of the state, so the slice to its end is the same slice.

  - mutant: "marsis_sim.physics.vehicle.dynamics.xǁFlexibleSpacecraftǁinitial_state__mutmut_28"
    line: "z if eta is None else np.asarray(eta, ),"
    kind: equivalent
    why: np.concatenate with the float quaternion and rates makes the state float whatever the dtype of eta.

  - mutant: "marsis_adcs.control_law.xǁNadirHoldLawǁcompute__mutmut_8"
    line: "w = np.asarray(omega_body_mci_est_rad_s, dtype=None).ravel().tolist()"
    kind: equivalent
    why: >-
      the rates are turned into Python numbers either way and checked finite; int and float
      rates give the same torques (the node passes message floats).
