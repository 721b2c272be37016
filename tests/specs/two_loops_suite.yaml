# A bench of two_loops_gp_ei.yaml's sets: its two first-order loops on two step sizes
# (tests/summary_test.cpp, core/report/tests/test_report_real_run.py).
suite_version: 1
name: two-loops-bench
seed: 3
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
  integrator.method: exact_zoh
objective: {plugin: iae_cost}
grid:
  reference.step_size: [[1.0, 1.0], [0.5, 2.0]]
