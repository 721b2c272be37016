suite_version: 1
name: paper_robust_held_out
description: >-
  The held-out cases of bench/specs/paper_robust.yaml, none of them a training case: the three
  manoeuvres at other payloads (0 to 5 kg), with encoder noise (2e-4 rad), and a manoeuvre never
  trained on (the arm's schedule with the base standing still), on the plant of
  bench/specs/paper.yaml.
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
  - {name: grab_and_go_0kg, plant: {scenario: ../scenarios/grab_and_go.yaml, payload: {mass: 0.0}}}
  - {name: grab_and_go_5kg, plant: {scenario: ../scenarios/grab_and_go.yaml, payload: {mass: 5.0}}}
  - name: grab_and_go_3.5kg_noise
    plant: {scenario: ../scenarios/grab_and_go.yaml, payload: {mass: 3.5}, sensor: {noise_std: 2.0e-4}}
  - {name: hard_stop_0kg, plant: {scenario: ../scenarios/hard_stop.yaml, payload: {mass: 0.0}}}
  - {name: hard_stop_2.5kg, plant: {scenario: ../scenarios/hard_stop.yaml, payload: {mass: 2.5}}}
  - {name: hard_stop_5kg, plant: {scenario: ../scenarios/hard_stop.yaml, payload: {mass: 5.0}}}
  - name: hard_stop_3.5kg_noise
    plant: {scenario: ../scenarios/hard_stop.yaml, payload: {mass: 3.5}, sensor: {noise_std: 2.0e-4}}
  - {name: fast_turn_0kg, plant: {scenario: ../scenarios/fast_turn.yaml, payload: {mass: 0.0}}}
  - {name: fast_turn_1kg, plant: {scenario: ../scenarios/fast_turn.yaml, payload: {mass: 1.0}}}
  - {name: fast_turn_2.5kg, plant: {scenario: ../scenarios/fast_turn.yaml, payload: {mass: 2.5}}}
  - name: fast_turn_1kg_noise
    plant: {scenario: ../scenarios/fast_turn.yaml, payload: {mass: 1.0}, sensor: {noise_std: 2.0e-4}}
  - {name: no_base_motion_3.5kg, plant: {scenario: ../scenarios/no_base_motion.yaml, payload: {mass: 3.5}}}
