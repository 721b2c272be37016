# paper_robust.yaml with the other two aggregates (docs/reproduction.md, section 6): the same
# law, cost, budget per joint and training cases, but the optimiser sees each candidate's worst
# training case (`aggregate: max`) or the mean of its worst two of the three (`aggregate: cvar`,
# alpha 0.5: ceil(0.5 * 3) = 2 episodes). Judged, like paper_robust.yaml's sets, on the training
# and the twelve held-out cases; the baseline meets the same cases and seeds as there, so its
# rows equal paper_robust.yaml's.
spec_version: 1
name: paper-robust-worst
description: paper_robust.yaml tuned on the worst training case (max) and on the worst two of three (CVaR 0.5)
seed: 7
plant:
  plugin: simbody.mobile_manipulator
  model: ../../models/robots/mir100_ur5_bh282.urdf
  scenario: ../../models/scenarios/grab_and_go.yaml
  payload: {mass: 3.5}
  control_rate: 1000
  integrator: {method: rk4, substeps: 1}
  actuator: {effort_limit: [150, 150, 150, 28, 28, 28], lag: 0.003}
  sensor: {delay_ticks: 1}
controllers:
  baseline:
    - plugin: pid
      joints: all
      # P-only trials of 1.5 s each, bracketing + regula falsi on Kp until the oscillation
      # neither grows nor decays (docs/controllers.md, section 4).
      tuning: {method: ziegler_nichols, experiment: ultimate_gain, rule: classic, max_duration: 1.5}
      # ZN's Ki (1e5..1e6 N*m/(rad*s) here) winds up while a joint sits at its torque limit and
      # spins the wrist off its range within 1.3 s; conditional integration prevents that.
      antiwindup: {method: clamping}
objective: {plugin: quadratic_cost, p: 1.0, q: 0.5, samples: 246}
episode: {max_saturation_time: 2.0, trial_timeout: 300}
study:
  - {stage: calibrate, controllers: [baseline]}
  - stage: tune_sequential
    from: baseline
    as: robust_max
    cases: ../../models/suites/paper_robust_train.yaml
    aggregate: max
    joints: [shoulder_pan, shoulder_lift, elbow]
    cost_on: tuned_joints
    candidate: &nlpid
      plugin: nonlinear_pid
      relative: true          # kp_min, kp_max, kd_max are multiples of the joint's ZN kp, kd
      antiwindup: {method: clamping}
      kp_min: 1.0
      kp_max: 1.0
      kd_max: 1.0
      search:
        kp_min: [0.2, 1.0]
        kp_max: [1.0, 3.0]
        tau_p: [0.5, 50.0, log]
        kd_max: [0.5, 3.0]
        tau_d: [0.5, 50.0, log]
    optimizer: {plugin: gp_ei, kernel: se_ard, evaluations: 20}
  - stage: tune_sequential
    from: baseline
    as: robust_cvar
    cases: ../../models/suites/paper_robust_train.yaml
    aggregate: cvar
    alpha: 0.5
    joints: [shoulder_pan, shoulder_lift, elbow]
    cost_on: tuned_joints
    candidate: *nlpid
    optimizer: {plugin: gp_ei, kernel: se_ard, evaluations: 20}
  - stage: compare
    controllers: [baseline, robust_max, robust_cvar]
    cases:
      train: ../../models/suites/paper_robust_train.yaml
      held_out: ../../models/suites/paper_robust_held_out.yaml
