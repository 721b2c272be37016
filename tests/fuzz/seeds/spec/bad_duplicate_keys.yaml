spec_version: 1
name: seed-tune
seed: 11
seed: 12
plant:
  plugin: test.oscillator
  duration: 0.5
  substeps: 10
controllers:
  baseline:
    - plugin: test.pd
      joints: all
      kp: 2.0
      kp: 3.0
      kd: 0.5
objective: {plugin: test.iae}
study:
  - stage: tune
    from: baseline
    as: tuned
    joints: [x]
    candidate:
      plugin: test.pd
      search: {kp: [0.5, 40.0, log], kd: [0.05, 10.0]}
      seed_from_baseline: false
    optimizer: {plugin: test.random, evaluations: 4, batch: 2}
  - stage: tune_sequential
    from: tuned
    as: again
    joints: [x]
    candidate:
      plugin: test.pd
      search: {kd: [0.1, 1.0]}
    optimizer: {plugin: test.random, evaluations: 2}
  - {stage: calibrate, controllers: [baseline]}
  - {stage: compare, controllers: [baseline, tuned, again]}
