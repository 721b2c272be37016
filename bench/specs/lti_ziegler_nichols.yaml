# Ziegler-Nichols on a process with a known answer: G(s) = 1/(s+1)^3 (lti.process, SUNDIALS
# CVODE), whose ultimate point is Ku = 8, Tu = 2*pi/sqrt(3) = 3.628 s (docs/controllers.md,
# table 5.1). Two PIDs are tuned, one by the ultimate-gain experiment and one by the
# Astrom-Hagglund relay (Ku = 4d/(pi a), within the describing function's few per cent), both with
# the classic rule; then both are compared on a set-point step at 1 s. Measured: ultimate gain
# Ku = 7.976 (-0.3 %, the 2 ms sample-and-hold's phase lag), Tu = 3.632 s (+0.1 %); relay
# Ku = 7.79, Tu = 3.685 s. There is no load step: the ZN experiments run on the plant's own
# schedule, and a load step inside the experiment's window moves Ku by 1 % (docs/controllers.md).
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
controllers:
  ultimate_gain:
    - plugin: pid
      joints: all
      tuning: {method: ziegler_nichols, experiment: ultimate_gain, rule: classic}
  relay:
    - plugin: pid
      joints: all
      tuning: {method: ziegler_nichols, experiment: relay, rule: classic}
objective: {plugin: iae_cost}
study:
  - {stage: calibrate, controllers: [ultimate_gain, relay]}
  - {stage: compare, controllers: [ultimate_gain, relay]}
