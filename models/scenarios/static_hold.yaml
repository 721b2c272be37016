scenario_version: 1
name: static_hold
description: >-
  The carry pose held still on a standing base: for calibration experiments (Ziegler-Nichols) and steady-state checks.
duration: 10.0
base:
  start: {x: 0.0, y: 0.0, yaw: 0.0}
joints:
  initial: {shoulder_pan: 0.0, shoulder_lift: -1.8, elbow: 2.0, wrist_1: -1.77, wrist_2: -1.5708,
            wrist_3: 0.0}
