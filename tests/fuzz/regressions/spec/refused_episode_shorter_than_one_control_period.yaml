spec_version: 1
name: half-a-tick
seed: 3
plant: {plugin: test.oscillator, duration: 0.005, control_rate: 100}
controllers:
  soft: [{plugin: test.pd, joints: all, kp: 1.0, kd: 0.2}]
objective: {plugin: test.iae}
study:
  - {stage: compare, controllers: [soft]}
