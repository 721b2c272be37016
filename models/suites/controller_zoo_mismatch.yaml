suite_version: 1
name: controller_zoo_mismatch
description: >-
  Model mismatch for the model-based controllers of bench/specs/controller_zoo.yaml, whose model
  believes the URDF's robot with a 3.5 kg drill, no friction (friction is never modelled there, so
  every case, the nominal one included, has unmodelled friction) and an ideal IMU: the true payload
  0 or 5 kg, the true links 20 % heavier or lighter, twice the friction, a noisy IMU and a slow,
  late one; and the world nominal while the controllers believe a 0 or 5 kg drill (each case's
  `controller:` block sets payload.mass of every controller that has a model). The PID families
  meet the same cases (they model nothing, so for them these are robustness cases, and the two
  belief cases are the nominal one).
seed: 2024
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
  - {name: nominal}
  - {name: true_payload_0kg, plant: {payload: {mass: 0.0}}}
  - {name: true_payload_5kg, plant: {payload: {mass: 5.0}}}
  - {name: links_plus_20, plant: {link_mass_scale: 1.2}}
  - {name: links_minus_20, plant: {link_mass_scale: 0.8}}
  - name: friction_times_2
    plant: {friction: {viscous: [4, 4, 4, 1, 1, 1], coulomb: [6, 6, 6, 2, 2, 2]}}
  - {name: imu_noise, plant: {imu: {accel_noise_std: 0.2, gyro_noise_std: 0.02}}}
  - {name: imu_100hz_10ms_late, plant: {imu: {rate: 100.0, delay_ticks: 10}}}
  - {name: hard_stop_imu_noise, plant: {scenario: ../scenarios/hard_stop.yaml, imu: {accel_noise_std: 0.2, gyro_noise_std: 0.02}}}
  # The belief wrong, the world right: the true drill is 3.5 kg; the models believe otherwise.
  - {name: believes_payload_0kg, controller: {payload: {mass: 0.0}}}
  - {name: believes_payload_5kg, controller: {payload: {mass: 5.0}}}
