# How much the Ziegler-Nichols baseline of paper.yaml depends on its recipe (docs/reproduction.md,
# section 2): the same ultimate-gain experiments (one per joint, P-only trials of 1.5 s) feed four
# PIDs - the classic rule of the paper, the classic rule with a derivative filter N = 10, the
# no-overshoot rule and Tyreus-Luyben - all with conditional integration, compared on the study's
# grab-and-go episode and J. About 100 s.
spec_version: 1
name: zn-rules
description: The study's ZN baseline under four tuning recipes, on the study's episode and cost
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
  classic:
    - plugin: pid
      joints: all
      tuning: {method: ziegler_nichols, experiment: ultimate_gain, rule: classic, max_duration: 1.5}
      antiwindup: {method: clamping}
  classic_n10:
    - plugin: pid
      joints: all
      tuning: {method: ziegler_nichols, experiment: ultimate_gain, rule: classic, max_duration: 1.5}
      antiwindup: {method: clamping}
      derivative: {n: [10]}
  no_overshoot:
    - plugin: pid
      joints: all
      tuning: {method: ziegler_nichols, experiment: ultimate_gain, rule: no_overshoot, max_duration: 1.5}
      antiwindup: {method: clamping}
  tyreus_luyben:
    - plugin: pid
      joints: all
      tuning: {method: ziegler_nichols, experiment: ultimate_gain, rule: tyreus_luyben, max_duration: 1.5}
      antiwindup: {method: clamping}
objective: {plugin: quadratic_cost, p: 1.0, q: 0.5, samples: 246}
episode: {max_saturation_time: 2.0, trial_timeout: 300}
study:
  - {stage: calibrate, controllers: [classic, classic_n10, no_overshoot, tyreus_luyben]}
  - {stage: compare, controllers: [classic, classic_n10, no_overshoot, tyreus_luyben]}
