suite_version: 1
name: controller_zoo_train
description: >-
  The one training case of bench/specs/controller_zoo.yaml: the paper's grab-and-go manoeuvre with
  the 3.5 kg drill, on the plant of bench/specs/paper.yaml (every family is tuned on it alone, as
  the paper tunes its NLPID).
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
