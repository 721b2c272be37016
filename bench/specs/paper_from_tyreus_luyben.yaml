# Ablation of the study (bench/specs/paper.yaml): the paper's NLPID tuning, but started from the
# Tyreus-Luyben rule instead of classic Ziegler-Nichols (the same ultimate-gain experiment; only
# the rule that turns Ku, Tu into gains differs). Tyreus-Luyben alone already beats the tuned
# NLPID on the paper's J (docs/reproduction.md, section 3): does the NLPID add to it?
# docs/reproduction.md, section 9.
spec_version: 1
name: paper-from-tyreus-luyben
description: The paper's NLPID tuning started from Tyreus-Luyben instead of classic ZN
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
      tuning: {method: ziegler_nichols, experiment: ultimate_gain, rule: tyreus_luyben, max_duration: 1.5}
      # ZN's Ki (1e5..1e6 N*m/(rad*s) here) winds up while a joint sits at its torque limit and
      # spins the wrist off its range within 1.3 s; conditional integration prevents that.
      antiwindup: {method: clamping}
objective: {plugin: quadratic_cost, p: 1.0, q: 0.5, samples: 246}
episode: {max_saturation_time: 2.0, trial_timeout: 300}
study:
  - {stage: calibrate, controllers: [baseline]}
  - stage: tune_sequential
    from: baseline
    as: tuned
    joints: [shoulder_pan, shoulder_lift, elbow]
    cost_on: tuned_joints
    candidate:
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
    # The study: GP with a squared-exponential kernel (ARD), expected improvement, 20 evaluations.
    optimizer: {plugin: gp_ei, kernel: se_ard, evaluations: 20}
  - {stage: compare, controllers: [baseline, tuned]}
