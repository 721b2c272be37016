# paper_normalised.yaml with one change: while a joint is tuned, J is scored on all six joints
# (`cost_on: all_joints`), so the optimiser sees what a joint's controller does to the others
# through the arm's dynamics. docs/reproduction.md, section 4, compares the two on this cost
# (on the current plant and seed 7 both end far below ZN) and section 8 over ten seeds. About 30 s
# of CPU.
spec_version: 1
name: paper-grab-and-go-normalised-all-joints
description: The study with a normalised cost, each joint tuned on the cost of all six joints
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
objective: {plugin: quadratic_cost, p: 1.0, q: 0.5, samples: 246, normalise: true, angle_scale: [0.01]}
episode: {max_saturation_time: 2.0, trial_timeout: 300}
study:
  - {stage: calibrate, controllers: [baseline]}
  - stage: tune_sequential
    from: baseline
    as: tuned
    joints: [shoulder_pan, shoulder_lift, elbow]
    cost_on: all_joints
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
