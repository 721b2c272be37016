# tests/specs/two_loops_gp_ei.yaml's two first-order loops with loop a tuned on cases: two
# set-point steps and one with measurement noise, each on two seeds, scored by the CVaR of the
# six episodes, a failed one counted at a cost. For python/tests/test_problem.py:
# a problem of this stage evaluates and journals what the stage does; the compare stage's train
# and held-out tables are read back as types.
spec_version: 1
name: two-loops-cases
seed: 7
plant:
  plugin: lti.process
  preset: {name: none}
  A: [-1.0, 0.0, 0.0, -0.5]
  B: [1.0, 0.0, 0.0, 1.0]
  C: [1.0, 0.0, 0.0, 1.0]
  inputs: 2
  channels: [a, b]
  duration: 4.0
  control_period: 0.01
  reference.step_time: 0.5
  reference.step_size: [1.0, 1.0]
  integrator.method: exact_zoh
controllers:
  baseline:
    - {plugin: pid, joints: all, kp: 1.0, ki: 0.5, kd: 0.0}
objective: {plugin: iae_cost}
study:
  - stage: tune
    from: baseline
    joints: [a]
    cases:
      seeds: 2
      cases:
        - {name: small, plant: {reference.step_size: [0.5, 1.0]}}
        - {name: large, plant: {reference.step_size: [2.0, 1.0]}}
        - {name: noisy, plant: {noise.std: [0.01, 0.0]}}
    aggregate: cvar
    alpha: 0.5
    failed_case_cost: 100.0
    candidate:
      plugin: pid
      kp: 1.0
      ki: 0.5
      kd: 0.0
      search: {kp: [0.2, 20.0, log], ki: [0.05, 10.0, log]}
    optimizer: {plugin: random_search, evaluations: 5}
  - stage: compare
    controllers: [baseline, tuned]
    cases:
      train: {cases: [{name: small, plant: {reference.step_size: [0.5, 1.0]}}]}
      held_out: {cases: [{name: huge, plant: {reference.step_size: [4.0, 1.0]}}], seeds: 2}
