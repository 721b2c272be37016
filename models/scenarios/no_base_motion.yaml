scenario_version: 1
name: no_base_motion
description: >-
  grab_and_go's arm schedule with the base standing still: the arm's own dynamics only.
duration: 25.0
base:
  start: {x: 0.0, y: 0.0, yaw: 0.0}
joints:
  # Stretched out, holding the drill just grasped in front of the base.
  initial: {shoulder_pan: 0.0, shoulder_lift: -0.2, elbow: 0.3, wrist_1: -1.67, wrist_2: -1.5708,
            wrist_3: 0.0}
  moves:
    # Bring the load in to the carry pose while the base starts moving.
    - {time: 1.0, duration: 3.0, event: arm_pull_in,
       target: {shoulder_lift: -1.8, elbow: 2.0, wrist_1: -1.77}}
    # After the abrupt stop, stretch the arm out to the side ...
    - {time: 9.6, duration: 1.4, event: arm_stretch,
       target: {shoulder_pan: 0.8, shoulder_lift: -0.3, elbow: 0.5}}
    # ... and pull it in again during the sharp turn.
    - {time: 11.0, duration: 2.0, event: arm_pull_in_turning,
       target: {shoulder_pan: 0.0, shoulder_lift: -1.8, elbow: 2.0}}
    # Place the drill in front of the base after the second drive.
    - {time: 20.0, duration: 2.5, event: arm_place,
       target: {shoulder_lift: -0.5, elbow: 0.9, wrist_1: -1.97}}
