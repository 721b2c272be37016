spec_version: 1
name: seed-compare
description: two controller sets on the oscillator
seed: 3
plant: {plugin: test.oscillator, mass: 2.0, stiffness: 4.0, duration: 1.0, control_rate: 100}
controllers:
  soft: [{plugin: test.pd, joints: all, kp: 1.0, kd: 0.2}]
  stiff:
    - {plugin: test.pd, joints: [x], kp: [8.0], kd: [1.5], bias: 0.1}
objective: {plugin: test.iae, effort_weight: 0.01}
episode: {record_every: 2, max_saturation_time: 0.5, divergence_margin: 1.0, trial_timeout: 10}
study:
  - {stage: compare, controllers: [soft, stiff]}
