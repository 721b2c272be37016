# lti_random_100.yaml with episodes 100x longer (40 s at 1 ms: 40,000 ticks), for
# bench/python/evaluate_overhead.py: the same 100 random-search trials on two first-order loops,
# where the episode, not the journal, is most of a trial.
spec_version: 1
name: lti-random-100-long
seed: 7
plant:
  plugin: lti.process
  preset: {name: none}
  A: [-1.0, 0.0, 0.0, -0.5]
  B: [1.0, 0.0, 0.0, 1.0]
  C: [1.0, 0.0, 0.0, 1.0]
  inputs: 2
  channels: [a, b]
  duration: 40.0
  control_period: 0.001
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
