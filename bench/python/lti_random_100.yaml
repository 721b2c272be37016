# A spec of bench/python/evaluate_overhead.py: the two first-order loops of
# tests/specs/two_loops_gp_ei.yaml, loop a tuned by 100 random-search trials (an optimiser that
# costs nothing next to an episode), nothing else. Its 400-tick episodes are short enough that
# the journal's write is a good part of a trial (lti_random_100_long.yaml: the opposite).
spec_version: 1
name: lti-random-100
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
    candidate:
      plugin: pid
      kp: 1.0
      ki: 0.5
      kd: 0.0
      search: {kp: [0.2, 20.0, log], ki: [0.05, 10.0, log]}
    optimizer: {plugin: random_search, evaluations: 100}
