# The other direction of model mismatch (docs/reproduction.md, section 9): the controller's model
# believes a 0, 3.5 or 5 kg drill while the true drill is 0, 3.5 or 5 kg. Computed torque with the
# base feed-forward at fixed gains (omega 30 rad/s, zeta 1, integral factor 0.2: a stiff,
# untuned setting, so that the belief and not a tuning decides), each belief on the three true
# payloads of the grab-and-go manoeuvre, with the plant of bench/specs/paper.yaml.
#   simtune run bench/specs/controller_belief_mismatch.yaml --out out/belief_mismatch --jobs 2
spec_version: 1
name: controller-belief-mismatch
description: Computed torque whose model believes 0, 3.5 or 5 kg, on true payloads of 0, 3.5 and 5 kg
seed: 7
plant:
  plugin: simbody.mobile_manipulator
  model: ../../models/robots/mir100_ur5_bh282.urdf
  scenario: ../../models/scenarios/grab_and_go.yaml
  payload: {mass: 3.5}
  control_rate: 1000
  integrator: {method: rk4, substeps: 1}
  actuator: {effort_limit: [150, 150, 150, 28, 28, 28], lag: 0.003}
  sensor: {delay_ticks: 1}
controllers:
  believes_3.5kg:
    - {plugin: computed_torque, joints: all, model: ../../models/robots/mir100_ur5_bh282.urdf,
       payload: {mass: 3.5}, omega: 30.0, zeta: 1.0, integral_factor: 0.2, base_feed_forward: true}
  believes_0kg:
    - {plugin: computed_torque, joints: all, model: ../../models/robots/mir100_ur5_bh282.urdf,
       payload: {mass: 0.0}, omega: 30.0, zeta: 1.0, integral_factor: 0.2, base_feed_forward: true}
  believes_5kg:
    - {plugin: computed_torque, joints: all, model: ../../models/robots/mir100_ur5_bh282.urdf,
       payload: {mass: 5.0}, omega: 30.0, zeta: 1.0, integral_factor: 0.2, base_feed_forward: true}
objective: {plugin: quadratic_cost, p: 1.0, q: 0.5, samples: 246}
episode: {max_saturation_time: 2.0, trial_timeout: 300}
study:
  - stage: compare
    controllers: [believes_3.5kg, believes_0kg, believes_5kg]
    cases:
      suite: ../../models/suites/controller_zoo_mismatch.yaml
      only: [nominal, true_payload_0kg, true_payload_5kg]
