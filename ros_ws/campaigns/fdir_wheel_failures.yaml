# The wheels' FDIR against a wheel failure of each kind on each of Mars Express's four wheels,
# at a dispersed time inside the periapsis doublet and (friction) a dispersed growth: how often
# is the failed wheel isolated within the stated time, with the pointing held on three
# (fdir_wheel_failure.yaml's requirements; the report's pass rates are the detection probability
# and the rate of runs without a false isolation, each with its Clopper-Pearson bounds).
# Version 1. Sources: [A] the project's assumption.
campaign:
  name: fdir_wheel_failures
  scenario: fdir_wheel_failure.yaml
  requirements: fdir_wheel_failure.yaml
  cases: 300
  seed: 20261221
  tier: inprocess
  sampling: random
  batch_cases: 16
  case_timeout_s: 120
dispersions:
  failed_wheel:                    # [A] each wheel alike
    path: faults.wheel_failure.wheel
    value: {dist: choice, values: [rw_1, rw_2, rw_3, rw_4]}
  failure_kind:                    # [A] each kind alike
    path: faults.wheel_failure.kind
    value: {dist: choice, values: [stuck, no_torque, friction]}
  failure_time:                    # [A] inside the doublet's two pulses (10-22 s), while the wheels work
    path: faults.wheel_failure.from_s
    value: {dist: uniform, low: 10.0, high: 20.0}
  friction_growth:                 # [A] a bearing degrading over 10 s to 100 s to a tenth of the motor's
    path: faults.wheel_failure.growth_nm_per_s     # torque (used by the friction kind alone)
    value: {dist: loguniform, low: 0.01, high: 0.1}
