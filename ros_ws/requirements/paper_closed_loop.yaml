# Software-in-the-loop requirements of the paper's closed-loop doublet scenario.
# Version 3 (each requirement's origin stated). Checked by `marsis sil` and the pytest harness
# against the recorded bag, and by the campaigns case by case; `marsis sil` prints each measured
# value beside its limit.
# Origins: [P] the paper's text, as the paper states it; [M] the project's choice, with how it
# was derived. An [M] limit set as a margin over the nominal loop is a design choice, not a
# measurement: a dispersed campaign may and does find cases beyond it (the campaign's report).
requirements:
  max_pointing_error_deg:          # peak |error| vs LVLH, Z-X-Y Euler angles
    roll: 0.01                     # [P] "roll and yaw essentially unaffected"
    pitch: 0.2                     # [P] "+/-0.2 deg"
    yaw: 0.01                      # [P] as roll
  settling:                        # after the disturbance ends, and staying so to the end of the run
    axis: pitch
    band_deg: 0.002                # |pitch| within +/-0.002 deg about zero (peak_to_peak_deg: 0.002
                                   # would ask for 0.002 deg peak to peak over a period, the paper's
                                   # open-loop figure, which the shipped loop does not reach in 100 s)
                                   # [M] the size of the paper's 0.002 deg figure, as a band
    max_s: 75.0                    # [M] a margin over the nominal loop of the slower vehicle set
                                   # (the mass budget's bus, predictive_closed_loop_flex_2pct;
                                   # the paper's scenarios settle sooner): the paper's own figure,
                                   # sub-arcsecond within 10 s of the input's end, no PD loop with
                                   # Table 3's gains on a vehicle of this inertia can meet (marsis
                                   # report: the pitch pole's time constant)
  min_oscillation_damping:         # the residual after the disturbance (damped-sine fit from 10 s on)
    axis: pitch
    ratio: 0.1                     # [M] the loop, not only the booms' 2 % structural damping, takes
                                   # the energy out (10x Table 3's gains leave the boom mode near 0.03)
  min_wheel_momentum_margin: 0.5   # [M] peak |h| <= 50 % of the 10 N m s capacity
  no_torque_saturation: true       # [M] the wheels' torque limit is never reached
  no_momentum_saturation: true     # [M] nor their momentum limit
  max_boom_tip_deflection_m: 0.15  # [M] a structural-load proxy; the paper states none
  realtime:                        # checked in real-time runs only
    max_command_latency_s: 0.05    # [M] p99 of state-to-command time, half the 0.1 s control period
    max_missed_steps: 0            # [M]
