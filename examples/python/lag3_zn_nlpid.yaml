# The paper's procedure in small, for the scipy example (tune_joint_scipy.py) and the Python
# tests: a PID on the third-order lag 1/(s+1)^3 (lti.process) tuned by Ziegler-Nichols
# (ultimate-gain experiment, classic rule), then a nonlinear PID seeded from its gains and tuned
# by gp_ei on the IAE of a set-point step and a load step; both compared. About 1 s of CPU.
spec_version: 1
name: lag3-zn-nlpid
seed: 11
plant:
  plugin: lti.process
  preset: {name: lag, order: 3}
  duration: 30.0
  control_period: 0.01
  reference.step_time: 1.0
  reference.step_size: [1.0]
  load.time: 15.0
  load.size: [0.5]
controllers:
  baseline:
    - plugin: pid
      joints: all
      tuning: {method: ziegler_nichols, experiment: ultimate_gain, rule: classic,
               end_before_events: [load_step]}
objective: {plugin: iae_cost}
study:
  - {stage: calibrate, controllers: [baseline]}
  - stage: tune
    from: baseline
    joints: [y]
    candidate:
      plugin: nonlinear_pid
      relative: true
      kp_min: 1.0
      kp_max: 1.0
      kd_max: 1.0
      search:
        kp_min: [0.2, 1.0]
        kp_max: [1.0, 3.0]
        tau_p: [0.5, 50.0, log]
        kd_max: [0.5, 3.0]
        tau_d: [0.5, 50.0, log]
    optimizer: {plugin: gp_ei, evaluations: 12}
  - {stage: compare, controllers: [baseline, tuned]}
