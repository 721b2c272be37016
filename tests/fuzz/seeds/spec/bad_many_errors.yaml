spec_version: 2
name: [not, a, name]
seed: -4
plant: {plugin: test.oscillator, stiffness: soft, duration: 0, unknown_key: 1}
controllers:
  c: [{plugin: test.pd, joints: [y, x, x]}, {plugin: no.such}]
  d: {plugin: test.pd}
objective: {plugin: test.iae, effort_weight: [1, 2]}
episode: {record_every: 0, trial_timeout: -1}
study:
  - {stage: compare, controllers: [c, missing]}
  - {stage: tune, from: nowhere, joints: [], candidate: {plugin: test.pd, search: {kp: [5, 1], bias: [0, 1], zz: [1, 2, cubic]}}, optimizer: {plugin: test.random, evaluations: 0}}
  - {stage: dance}
