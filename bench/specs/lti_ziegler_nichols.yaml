# Ziegler-Nichols on a process with a known answer: G(s) = 1/(s+1)^3 (lti.process, SUNDIALS
# CVODE), whose ultimate point is Ku = 8, Tu = 2*pi/sqrt(3) = 3.628 s (docs/controllers.md,
# table 5.1). Two PIDs are tuned, one by the ultimate-gain experiment and one by the
# Astrom-Hagglund relay (Ku = 4d/(pi a), within the describing function's few per cent), both with
# the classic rule; then both are compared on a set-point step at 1 s and a load step at 25 s.
# The experiments run on the plant's own schedule; `end_before_events: [load_step]` ends every
# trial before the load step, which would otherwise enter the measured oscillation and move Ku
# by about 1 % (docs/controllers.md, section 4.5). Measured: ultimate gain Ku = 7.976 (-0.3 %, the
# 2 ms sample-and-hold's phase lag), Tu = 3.632 s (+0.1 %); relay Ku = 7.757 (-3.0 %, the
# describing function's error), Tu = 3.690 s (+1.7 %).
spec_version: 1
name: lti-ziegler-nichols
description: ZN by ultimate gain and by relay on 1/(s+1)^3, against the analytic Ku and Tu
seed: 3
plant:
  plugin: lti.process
  preset: {name: lag, order: 3}
  duration: 60.0
  control_period: 0.002
  reference.step_time: 1.0
  reference.step_size: [1.0]
  load.time: 25.0
  load.size: [0.5]
controllers:
  ultimate_gain:
    - plugin: pid
      joints: all
      tuning: {method: ziegler_nichols, experiment: ultimate_gain, rule: classic,
               end_before_events: [load_step]}
  relay:
    - plugin: pid
      joints: all
      tuning: {method: ziegler_nichols, experiment: relay, rule: classic,
               end_before_events: [load_step]}
objective: {plugin: iae_cost}
study:
  - {stage: calibrate, controllers: [ultimate_gain, relay]}
  - {stage: compare, controllers: [ultimate_gain, relay]}
