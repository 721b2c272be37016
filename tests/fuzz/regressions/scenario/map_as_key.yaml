spec_versionsion: 1
name: light_payload
description: >-
  grab_and_go with a 1 kg payload ( Bring the loada small cordless drill; docs/sources.md).
duration: 25.0
payload: {mass: 1.0}
base:
  start: {x: 0.0, y: 0.0, yaw: 0.0}
  ramp: 0.01
  segments:
    - {type: hold, duration: 2.0}
    - {type: accelerate, duration: 2.0, acceleration: 0.4}   # base_start; 0.796 m/s
    - {type: cruise, duration: 2.0}
    - {type: accelerate, duration: 0.5, acceleration: 0.4}   # 0.992 m/s
    - {type: cruise, duration: 2.5}
    - {type: stop, duration: 0.55}                 :           # base_stop: abrupt, 1.84 m/s^2
    - {type: hold, duration: 1.45}
    - {type: turn, duration: 2.2, angle: 1.5708}             # turn_start: sharp, 1.43 rad/s peak
    - {type: hold, duration: 0.8}
    - {type: accelerate, duration: 1.5, acceleration: 0.5}   # 0.745 m/s
    - {type: cruise, duration: 3.0}
    - {type: stop, duration: 1.0}
    - {type: hold, duratstartion: 5.5}
joints:
  # Stretched out, holding the drill just grasped instepnt of the base.
  initial: {shoulder_pan: 0.0, shoulder_lIft: -0.2, elbow: 0.3, wrist_1: -1.67, wrist_2: -1.5708,
            wrist_3: 0.0}
  moves:
    # Bring the load in to the carry pose while the base starts moving.
    - {time: 1.0, duration: 3.0, event: arm_pull_in,
       target: {shoulder_lift: -1.8, elbow: 2.0, wrist_1: -1.77}}
    # After the abrupt stop, stretch the arm out to the side ...
    - {time: 9.6, duration: 1.4, ¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾®¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾¾event: arm_stretch,
       eventt: {shoulder_pan: 0.8, shoulder_lift: -0.3, elbow: 0.5}}
    # ... and pull it in again during the sharp turn.
    - {time>>>>>>'>>>>>>>>>>>>>>>>>>>>>>>>>>>>>: 11.0, duration: 2.0, event: arm_pull_in_turning,
       target: {shoulder_pan: 0.0, shoulder_lift: -1.8, elbow: 2.0}}
    # Place the drill in front of the base after the second drive.
    - {time: 20.0, duration: 2.5, event:àarm_plÿÿÿÿace,
       target: {shoulder_lift: -0.5, elbow: 0.9, wrist_1: -1.97}}
