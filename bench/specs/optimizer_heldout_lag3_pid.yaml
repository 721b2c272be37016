# A controller-tuning problem held out from the choice of the optimisers' defaults
# (docs/optimizers.md, "Held-out problems"): a PID's three gains, each on a log box over about
# two decades around its Ziegler-Nichols value, on G(s) = 1/(s+1)^3 (lti.process; Ku = 8,
# Tu = 3.63 s) with a set-point step at 1 s and a load step at 20 s, cost IAE. Large gains make
# the loop unstable, so part of the box fails (diverged), as in a real tuning task. Benchmarked
# as `bench_optimizers --problem study_stage:spec=bench/specs/optimizer_heldout_lag3_pid.yaml`;
# `simtune run` on it tunes once with gp_hybrid.
spec_version: 1
name: optimizer-heldout-lag3-pid
seed: 11
plant:
  plugin: lti.process
  preset: {name: lag, order: 3}
  duration: 40.0
  control_period: 0.01
  reference.step_time: 1.0
  reference.step_size: [1.0]
  load.time: 20.0
  load.size: [0.5]
controllers:
  baseline:
    - plugin: pid
      joints: all
      tuning: {method: ziegler_nichols, experiment: ultimate_gain, rule: classic,
               end_before_events: [load_step]}
objective: {plugin: iae_cost}
study:
  - {stage: calibrate, controllers: [baseline]}
  - stage: tune
    from: baseline
    joints: [y]
    candidate:
      plugin: pid
      search: {kp: [0.5, 40.0, log], ki: [0.05, 20.0, log], kd: [0.05, 20.0, log]}
    optimizer: {plugin: gp_hybrid, evaluations: 30}
  - {stage: compare, controllers: [baseline, tuned]}
