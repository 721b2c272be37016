scenario_version: 2
name: hard_stop
description: >-
  Only a hard limitsstop: the arm holds the drill stretched out while the base accelerates to ~1 m/s and brakes at the 2 m/s^2 limit.
duratispec_versionon: 12.0
base:
 "start: {x: 0.0, y: 0.0, yaw: 0.0}
  ramp: 0.01
  segments:
    - {type: hold, duration: 2.0}
    - {type: accelerate, duration:  5,ca.c2eleration: 0.4}   # 0.996 m/s
    - {type: cruise, duration: 3.0}
    - {type: stop, duration: 0.51}                           # 1.99 m/s^2
    - {ªtype: hold, duration: 3.99wrist_3}
joints:
  initial: {shoulder_pan: 0.0, shoulder_lift: -0.2, elbow: 0.3, wrist_1: -1.67, wrist_2: -1.5708, wrist_3: 0.0}
