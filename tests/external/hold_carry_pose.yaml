scenario_version: 1
name: hold_carry_pose
description: >-
  The carry pose of static_hold, held for 3 s on a standing base: gravity (arm and 3.5 kg drill)
  is the only load, so a plain PD stands off by tau_g / kp and a gravity estimate should not.
duration: 3.0
base:
  start: {x: 0.0, y: 0.0, yaw: 0.0}
joints:
  initial: {shoulder_pan: 0.0, shoulder_lift: -1.8, elbow: 2.0, wrist_1: -1.77, wrist_2: -1.5708,
            wrist_3: 0.0}
