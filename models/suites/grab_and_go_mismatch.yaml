suite_version: 1
name: grab_and_go_mismatch
description: >-
  Model mismatch on the grab-and-go manoeuvre: friction and rotor inertia 20 % off the values the
  controllers were tuned on, and a payload whose centre of mass sits further out.
seed: 2023
plant:
  plugin: simbody.mobile_manipulator
  model: ../robots/mir100_ur5_bh282.urdf
  scenario: ../scenarios/grab_and_go.yaml
  integrator: {method: rk4, substeps: 1}
objective: {plugin: quadratic_cost, p: 1.0, q: 0.5, samples: 246}
episode: {max_saturation_time: 2.0, trial_timeout: 300}
cases:
  - {name: nominal}
  - name: friction_plus_20
    plant: {friction: {viscous: [2.4, 2.4, 2.4, 0.6, 0.6, 0.6], coulomb: [3.6, 3.6, 3.6, 1.2, 1.2, 1.2]}}
  - name: friction_minus_20
    plant: {friction: {viscous: [1.6, 1.6, 1.6, 0.4, 0.4, 0.4], coulomb: [2.4, 2.4, 2.4, 0.8, 0.8, 0.8]}}
  - {name: rotor_inertia_plus_20, plant: {rotor_inertia: [0.12]}}
  - {name: rotor_inertia_minus_20, plant: {rotor_inertia: [0.08]}}
  - {name: payload_com_far, plant: {payload: {com: [0.0, 0.0, 0.22]}}}
