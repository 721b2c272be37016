# The test oscillator (tests/plugins) with two masses and two initial positions: tuned on the
# CVaR of its cases with a failed case counted at a cost, compared on a training and a held-out
# case (two seeds). Run with --plugin-path to the test plugins (tests/summary_test.cpp).
spec_version: 1
name: summary-cases
seed: 5
plant: {plugin: test.oscillator, duration: 2.0, x0: 1.0}
controllers:
  baseline:
    - {plugin: test.pd, joints: all, kp: 2.0, kd: 0.5}
objective: {plugin: test.iae, effort_weight: 0.01}
study:
  - stage: tune_sequential
    from: baseline
    joints: [x]
    cases:
      grid: {mass: [0.5, 2.0], x0: [1.0, -0.5]}
    aggregate: cvar
    alpha: 0.5
    failed_case_cost: 100.0
    candidate:
      plugin: test.pd
      kp: 2.0
      kd: 0.5
      search: {kp: [0.5, 40.0, log], kd: [0.05, 10.0, log]}
    optimizer: {plugin: test.random, evaluations: 4}
  - stage: compare
    controllers: [baseline, tuned]
    cases:
      train: {cases: [{name: light, plant: {mass: 0.5}}]}
      held_out: {cases: [{name: heavy, plant: {mass: 3.0}}], seeds: 2}
