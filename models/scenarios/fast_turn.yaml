scenario_version: 1
name: fast_turn
description: >-
  Fast turns on the spot (beyond the MiR planner's limits) with the arm stretched out to the side, where the centrifugal and Euler loads on the shoulder are largest.
duration: 8.0
limits: {yaw_rate: 2.5, yaw_acceleration: 4.0}
base:
  start: {x: 0.0, y: 0.0, yaw: 0.0}
  ramp: 0.01
  segments:
    - {type: hold, duration: 2.0}
    - {type: turn, duration: 1.4, angle: 1.5708}    # 3.25 rad/s^2, 2.24 rad/s peak
    - {type: hold, duration: 1.5}
    - {type: turn, duration: 1.4, angle: -1.5708}
    - {type: hold, duration: 1.7}
joints:
  initial: {shoulder_pan: 1.2, shoulder_lift: -0.2, elbow: 0.3, wrist_1: -1.67, wrist_2: -1.5708,
            wrist_3: 0.0}
