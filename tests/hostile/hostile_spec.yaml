# The plant and objective of the hostile-trials test (hostile_trials_test.cpp draws the
# controller parameters). The study's robot and payload on a short scenario.
spec_version: 1
name: hostile-trials
seed: 99
plant:
  plugin: simbody.mobile_manipulator
  model: ../../models/robots/mir100_ur5_bh282.urdf
  scenario: short_grab.yaml
  payload: {mass: 3.5}
controllers:
  pid_all: [{plugin: pid, joints: all, kp: 100.0, kd: 5.0}]
  nonlinear_pid_all:
    - {plugin: nonlinear_pid, joints: all, kp_min: 50.0, kp_max: 100.0, kd_max: 5.0}
objective: {plugin: quadratic_cost, p: 1.0, q: 0.5, samples: 60}
episode: {trial_timeout: 30, max_saturation_time: 0.2}
study:
  - {stage: compare, controllers: [pid_all, nonlinear_pid_all]}
