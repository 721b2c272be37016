# One leaderboard of controller families on the study's plant (docs/reproduction.md, section 9):
# the two PID baselines from the same Ziegler-Nichols experiments (classic rule, Tyreus-Luyben),
# the paper's BO-tuned nonlinear PID, the two ablations the study lacks (a linear PID tuned by the
# same GP-EI budget, seeding and cost; the NLPID tuned from Tyreus-Luyben instead of classic ZN)
# and the model-based families (gravity-compensated PID, computed torque, each with and without
# the feed-forward of the IMU-measured base motion, and a disturbance-observer PID). Every tuned
# family gets 60 episodes of GP-EI on the same training case (the grab-and-go episode, as the
# paper: 20 per joint for the joint-by-joint PID families, 60 for one search over all six joints
# for the model-based ones) and the study's J. They are judged on the grab-and-go episode, on
# twelve held-out cases, on the 30-case robustness suite and on model-mismatch cases.
#   simtune run bench/specs/controller_zoo.yaml --out out/controller_zoo --jobs 2
#   simtune report out/controller_zoo        # report.md: the leaderboard table and figure
spec_version: 1
name: controller-zoo
description: PID baselines, the paper's NLPID, its ablations and model-based families on one leaderboard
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
  zn_classic:
    - plugin: pid
      joints: all
      tuning: {method: ziegler_nichols, experiment: ultimate_gain, rule: classic, max_duration: 1.5}
      antiwindup: {method: clamping}
  tyreus_luyben:
    - plugin: pid
      joints: all
      tuning: {method: ziegler_nichols, experiment: ultimate_gain, rule: tyreus_luyben, max_duration: 1.5}
      antiwindup: {method: clamping}
objective: {plugin: quadratic_cost, p: 1.0, q: 0.5, samples: 246}
episode: {max_saturation_time: 2.0, trial_timeout: 300}
study:
  - {stage: calibrate, controllers: [zn_classic, tyreus_luyben]}
  # The paper's procedure (bench/specs/paper.yaml).
  - stage: tune_sequential
    from: zn_classic
    as: nlpid_paper
    joints: [shoulder_pan, shoulder_lift, elbow]
    cost_on: tuned_joints
    candidate:
      plugin: nonlinear_pid
      relative: true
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
  # Ablation 1: the same law with its nonlinearity off (tau_p = tau_d = 0: Kp = kp_min and
  # Kd = kd_max, a linear PID with Ki from ZN), same seeding, cost, optimiser and budget.
  - stage: tune_sequential
    from: zn_classic
    as: pid_bo
    joints: [shoulder_pan, shoulder_lift, elbow]
    cost_on: tuned_joints
    candidate:
      plugin: nonlinear_pid
      relative: true
      antiwindup: {method: clamping}
      kp_min: 1.0
      kp_max: 3.0
      kd_max: 1.0
      tau_p: 0.0
      tau_d: 0.0
      search:
        kp_min: [0.2, 3.0]
        kd_max: [0.5, 3.0]
    optimizer: {plugin: gp_ei, kernel: se_ard, evaluations: 20}
  # Ablation 2: the paper's NLPID tuned from Tyreus-Luyben instead of classic ZN.
  - stage: tune_sequential
    from: tyreus_luyben
    as: nlpid_from_tl
    joints: [shoulder_pan, shoulder_lift, elbow]
    cost_on: tuned_joints
    candidate:
      plugin: nonlinear_pid
      relative: true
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
  # Model-based families: one controller over all six joints, its gains one search (a multiplier
  # of each joint's ZN gain, or one natural frequency and damping for every joint), 60 episodes.
  - stage: tune
    from: zn_classic
    as: gravity_pid
    joints: [shoulder_pan, shoulder_lift, elbow, wrist_1, wrist_2, wrist_3]
    candidate:
      plugin: gravity_compensated_pid
      model: ../../models/robots/mir100_ur5_bh282.urdf
      relative: true
      antiwindup: {method: clamping}
      kp: 1.0
      ki: 1.0
      kd: 1.0
      search:
        kp: [0.05, 2.0, log]
        ki: [0.001, 1.0, log]
        kd: [0.1, 3.0, log]
    optimizer: {plugin: gp_ei, kernel: se_ard, evaluations: 60}
  - stage: tune
    from: zn_classic
    as: gravity_pid_ff
    joints: [shoulder_pan, shoulder_lift, elbow, wrist_1, wrist_2, wrist_3]
    candidate:
      plugin: gravity_compensated_pid
      model: ../../models/robots/mir100_ur5_bh282.urdf
      base_feed_forward: true
      relative: true
      antiwindup: {method: clamping}
      kp: 1.0
      ki: 1.0
      kd: 1.0
      search:
        kp: [0.05, 2.0, log]
        ki: [0.001, 1.0, log]
        kd: [0.1, 3.0, log]
    optimizer: {plugin: gp_ei, kernel: se_ard, evaluations: 60}
  - stage: tune
    from: zn_classic
    as: computed_torque
    joints: [shoulder_pan, shoulder_lift, elbow, wrist_1, wrist_2, wrist_3]
    candidate:
      plugin: computed_torque
      model: ../../models/robots/mir100_ur5_bh282.urdf
      omega: 30.0
      zeta: 1.0
      search:
        omega: [5.0, 120.0, log]
        zeta: [0.4, 2.0]
        integral_factor: [0.0, 0.5]
    optimizer: {plugin: gp_ei, kernel: se_ard, evaluations: 60}
  - stage: tune
    from: zn_classic
    as: computed_torque_ff
    joints: [shoulder_pan, shoulder_lift, elbow, wrist_1, wrist_2, wrist_3]
    candidate:
      plugin: computed_torque
      model: ../../models/robots/mir100_ur5_bh282.urdf
      base_feed_forward: true
      omega: 30.0
      zeta: 1.0
      search:
        omega: [5.0, 120.0, log]
        zeta: [0.4, 2.0]
        integral_factor: [0.0, 0.5]
    optimizer: {plugin: gp_ei, kernel: se_ard, evaluations: 60}
  - stage: tune
    from: zn_classic
    as: dob_pid
    joints: [shoulder_pan, shoulder_lift, elbow, wrist_1, wrist_2, wrist_3]
    candidate:
      plugin: dob_pid
      model: ../../models/robots/mir100_ur5_bh282.urdf
      relative: true
      antiwindup: {method: clamping}
      kp: 1.0
      ki: 0.01
      kd: 1.0
      bandwidth: 50.0
      search:
        kp: [0.05, 2.0, log]
        ki: [0.001, 1.0, log]
        kd: [0.1, 3.0, log]
        bandwidth: [5.0, 200.0, log]
    optimizer: {plugin: gp_ei, kernel: se_ard, evaluations: 60}
  # The leaderboard: the grab-and-go episode and the held-out cases, the robustness suite, and
  # the model-mismatch cases; every table against zn_classic (the stage's first set).
  - stage: compare
    controllers: [zn_classic, tyreus_luyben, nlpid_paper, pid_bo, nlpid_from_tl, gravity_pid,
                  gravity_pid_ff, computed_torque, computed_torque_ff, dob_pid]
    cases:
      train: ../../models/suites/controller_zoo_train.yaml
      held_out: ../../models/suites/paper_robust_held_out.yaml
  - stage: compare
    controllers: [zn_classic, tyreus_luyben, nlpid_paper, pid_bo, nlpid_from_tl, gravity_pid,
                  gravity_pid_ff, computed_torque, computed_torque_ff, dob_pid]
    cases: ../../models/suites/grab_and_go_robustness.yaml
  - stage: compare
    controllers: [zn_classic, tyreus_luyben, nlpid_paper, pid_bo, nlpid_from_tl, gravity_pid,
                  gravity_pid_ff, computed_torque, computed_torque_ff, dob_pid]
    cases: ../../models/suites/controller_zoo_mismatch.yaml
