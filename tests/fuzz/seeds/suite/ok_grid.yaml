suite_version: 1
name: seed-suite
description: stiffness and mass grid plus a mismatch case
seed: 9
seeds: 2
plant: {plugin: test.oscillator, duration: 0.5}
objective: {plugin: test.iae, effort_weight: 0.0}
episode: {record_every: 1, trial_timeout: 5}
grid:
  stiffness: [1.0, 4.0, 9.0]
  mass: [0.5, 2.0]
cases:
  - {name: heavy, plant: {mass: 10.0}}
  - {name: damped, plant: {damping: 3.0, x0: 0.2}}
