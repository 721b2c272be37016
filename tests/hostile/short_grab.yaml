scenario_version: 1
name: hostile_short
description: >-
  A 0.3 s slice of grab-and-go for the hostile-trials test: the base accelerates and stops
  hard while the stretched-out arm starts pulling in, so every joint sees a reference move, a
  base disturbance and a payload. Short so that a thousand trials fit in CI.
duration: 0.3
base:
  start: {x: 0.0, y: 0.0, yaw: 0.0}
  ramp: 0.01
  segments:
    - {type: accelerate, duration: 0.15, acceleration: 1.5}
    - {type: stop, duration: 0.15}
joints:
  initial: {shoulder_pan: 0.0, shoulder_lift: -0.2, elbow: 0.3, wrist_1: -1.67, wrist_2: -1.5708,
            wrist_3: 0.0}
  moves:
    - {time: 0.02, duration: 0.25, target: {shoulder_pan: 0.1, shoulder_lift: -0.3, elbow: 0.4,
                                            wrist_1: -1.6, wrist_2: -1.5, wrist_3: 0.1}}
