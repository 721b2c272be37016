# Calibration and compare through every executor (tests/executors_test.cpp): two decoupled third-
# order lags, G_a = 1/(s+1)^3 and G_b = 8/(s+2)^3 (lti.process, exact zero-order hold), one PID
# driving both and tuned by Ziegler-Nichols: one experiment per joint, which the calibrate stage
# hands to the executor at once. Both loops have Ku = 8 (|G| = 1/8 where the phase is -180
# degrees); Tu = 2 pi / sqrt(3) = 3.628 s for a, half that (1.814 s) for b. The compare stage's
# episodes come back with their traces from wherever they ran.
spec_version: 1
name: two-lags-zn
seed: 5
plant:
  plugin: lti.process
  preset: {name: none}
  A: [-1, 0, 0, 0, 0, 0,
      1, -1, 0, 0, 0, 0,
      0, 1, -1, 0, 0, 0,
      0, 0, 0, -2, 0, 0,
      0, 0, 0, 2, -2, 0,
      0, 0, 0, 0, 2, -2]
  B: [1, 0,
      0, 0,
      0, 0,
      0, 2,
      0, 0,
      0, 0]
  C: [0, 0, 1, 0, 0, 0,
      0, 0, 0, 0, 0, 1]
  inputs: 2
  channels: [a, b]
  duration: 30.0
  control_period: 0.002
  reference.step_time: 1.0
  reference.step_size: [1.0, 1.0]
  integrator.method: exact_zoh
controllers:
  zn:
    - plugin: pid
      joints: all
      tuning: {method: ziegler_nichols, experiment: ultimate_gain, rule: classic}
objective: {plugin: iae_cost}
study:
  - {stage: calibrate, controllers: [zn]}
  - {stage: compare, controllers: [zn]}
