suite_version: 1
name: paper_robust_train
description: >-
  The training cases of bench/specs/paper_robust.yaml: the paper's grab-and-go manoeuvre with the
  3.5 kg drill, a hard stop with 1 kg and a fast turn with 5 kg, on the plant of
  bench/specs/paper.yaml. Three cases keep a tuning run to a few minutes.
seed: 2022
seeds: 1
plant:
  plugin: simbody.mobile_manipulator
  model: ../robots/mir100_ur5_bh282.urdf
  scenario: ../scenarios/grab_and_go.yaml
  payload: {mass: 3.5}
  control_rate: 1000
  integrator: {method: rk4, substeps: 1}
  actuator: {effort_limit: [150, 150, 150, 28, 28, 28], lag: 0.003}
  sensor: {delay_ticks: 1}
objective: {plugin: quadratic_cost, p: 1.0, q: 0.5, samples: 246}
episode: {max_saturation_time: 2.0, trial_timeout: 300}
cases:
  - {name: grab_and_go_3.5kg, plant: {scenario: ../scenarios/grab_and_go.yaml, payload: {mass: 3.5}}}
  - {name: hard_stop_1kg, plant: {scenario: ../scenarios/hard_stop.yaml, payload: {mass: 1.0}}}
  - {name: fast_turn_5kg, plant: {scenario: ../scenarios/fast_turn.yaml, payload: {mass: 5.0}}}
