spec_version: 1
name: twice
seed: 3
plant: {plugin: test.oscillator, duration: 1.0}
controllers:
  soft: [{plugin: test.pd, joints: all, kp: 1.0, kd: 0.2}]
objective: {plugin: test.iae}
study:
  - {stage: compare, controllers: [soft, soft]}
