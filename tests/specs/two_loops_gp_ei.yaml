# One tuning study for every executor (tests/executors_test.cpp, tests/mpi/mpi_test.cpp): two
# decoupled first-order lags, y_a' = -y_a + u_a and y_b' = -0.5 y_b + u_b (lti.process, exact
# zero-order-hold discretisation), one PID each. Loop a is tuned by gp_ei, whose every ask after
# the initial design depends on the costs told before; the cost is loop a's alone (`cost_on:
# tuned_joints`, the default), so an executor that scored both loops, or reordered or lost a
# result, gives other numbers.
spec_version: 1
name: two-loops-gp-ei
seed: 7
plant:
  plugin: lti.process
  preset: {name: none}
  A: [-1.0, 0.0, 0.0, -0.5]
  B: [1.0, 0.0, 0.0, 1.0]
  C: [1.0, 0.0, 0.0, 1.0]
  inputs: 2
  channels: [a, b]
  duration: 4.0
  control_period: 0.01
  reference.step_time: 0.5
  reference.step_size: [1.0, 1.0]
  integrator.method: exact_zoh
controllers:
  baseline:
    - {plugin: pid, joints: all, kp: 1.0, ki: 0.5, kd: 0.0}
objective: {plugin: iae_cost}
study:
  - stage: tune
    from: baseline
    joints: [a]
    candidate:
      plugin: pid
      kp: 1.0
      ki: 0.5
      kd: 0.0
      search: {kp: [0.2, 20.0, log], ki: [0.05, 10.0, log]}
    optimizer: {plugin: gp_ei, evaluations: 10, batch: 2, initial_design: 4}
  - {stage: compare, controllers: [baseline, tuned]}
