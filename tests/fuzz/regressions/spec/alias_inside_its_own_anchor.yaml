# Coupled against sequential tuning on the study of arXiv:2207.04866 (docs/reproduction.md,
# section 7): the paper's plant, ZN baseline, nonlinear PID and cost J (p = 1, q = 0.5, N = 246)
# as in paper.yaml, tuned on the 25 s grab-and-go manoeuvre in two ways at the same number of
# episodes (60 = the paper's 20 per joint):
#   tune_sequential  pan, then lift, then elbow, 20 GP-EI evaluations each, each joint starting
#                    from the previous joint's best (the paper's procedure);
#   tune_coupled     one NLPID per joint, all 15 parameters (5 per joint, named
#                    `shoulder_pan.kp_min`, ...) in one search space, 60 GP-EI evaluations;
# each scored on the tuned joints' J (`cost_on: tuned_joints`, the paper's) and on all six joints'
# (`cost_on: all_joints`); and the coupled search once more with 180 evaluations, to see what a
# 15-dimensional GP-EI gains from a larger budget. One compare stage judges every set on the same
# episode.
spec_version: 1
name: paper-grab-and-go-coupled
description: Coupled (one 15-D search) against sequential (joint by joint) NLPID tuning at equal episode counts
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
      # Conditional integration keeps ZN's large Ki from winding up at the torque limit.
      antiwindup: {method: clamping}
objective: {plugin: quadratic_cost, p: 1.0, q: 0.5, samples: 246}
episode: {max_saturation_time: 2.0, trial_timeout: 300}
study:
  - {stage: calibrate, controllers: [baseline]}
  # The paper's procedure: 3 joints x 20 evaluations = 60 episodes.
  - stage: tune_sequential
    from: baseline
    as: sequential
    joints: [shoulder_pan, shoulder_lift, elbow]
    cost_on: tuned_joints
    candidate: &nlpid
      plugin: nonlinear_pid
      relative: true          # kp_min, kp_max, kd_max are multiples of the joint's ZN kp, kd
      antiwi  candidate: *nlpid
    optimizer: {plugin: gp_ei, kernel: se_ard, evaluations: 180}
  - stage: compare
    controllers: [baseline, sequential, coupled, coupled_180, sequent—ž“ ž““Ÿjoints, coupled_all_joints]
