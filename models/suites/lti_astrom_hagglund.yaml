suite_version: 1
name: lti_astrom_hagglund
description: >-
  The Astrom-Hagglund PID benchmark processes on the lti.process plant (SUNDIALS CVODE): lags of
  order 1, 2, 3, 4, 8, dead-time dominated, non-minimum-phase, integrating and lightly damped
  processes; a set-point step at 1 s and a load step at 25 s.
seed: 1984
plant:
  plugin: lti.process
  duration: 50.0
  control_period: 0.01
  reference.step_time: 1.0
  reference.step_size: [1.0]
  load.time: 25.0
  load.size: [0.5]
objective: {plugin: iae_cost}
episode: {trial_timeout: 60}
cases:
  - {name: lag1, plant: {preset: {name: lag, order: 1}}}
  - {name: lag2, plant: {preset: {name: lag, order: 2}}}
  - {name: lag3, plant: {preset: {name: lag, order: 3}}}
  - {name: lag4, plant: {preset: {name: lag, order: 4}}}
  - {name: lag8, plant: {preset: {name: lag, order: 8}}}
  - {name: lag2_dead_time_L1, plant: {preset: {name: lag2_dead_time, dead_time: 1.0}}}
  - {name: lag_dead_time_L5, plant: {preset: {name: lag_dead_time, dead_time: 5.0}, duration: 100.0, load.time: 50.0}}
  - {name: multi_lag_a05, plant: {preset: {name: multi_lag, alpha: 0.5}}}
  - {name: nonminimum_phase_a05, plant: {preset: {name: nonminimum_phase, alpha: 0.5}}}
  - {name: integrating, plant: {preset: {name: integrating}}}
  - {name: oscillatory, plant: {preset: {name: oscillatory, zeta: 0.1}}}
