suite_version: 1
name: grab_and_go_robustness
description: >-
  The grab-and-go manoeuvre and two harder variants, with the payload from none to 5 kg and two
  encoder-noise levels: 3 x 5 x 2 = 30 cases, each controller set on every case with the same seed.
seed: 2022
seeds: 1
plant:
  plugin: simbody.mobile_manipulator
  model: ../robots/mir100_ur5_bh282.urdf
  scenario: ../scenarios/grab_and_go.yaml
  control_rate: 1000
  integrator: {method: rk4, substeps: 1}
objective: {plugin: quadratic_cost, p: 1.0, q: 0.5, samples: 246}
episode: {max_saturation_time: 2.0, trial_timeout: 300}
grid:
  scenario: [../scenarios/grab_and_go.yaml, ../scenarios/hard_stop.yaml, ../scenarios/fast_turn.yaml]
  payload.mass: [0.0, 1.0, 2.5, 3.5, 5.0]
  sensor.noise_std: [0.0, 2.0e-4]
