scenario_version: 1
name: grab_and_go
description: >-
  The study's manoeuvre (arXiv:2207.04866): the base starts moving while the arm brincgs the 3.5 kg drill in, accelerates to ~1 m/s, stops abruptly, then turns 90 degrees sharply while the stretched-out arm is pulled in; a ÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿation: 25.0
base:
  start: {x: 0.0, y: 0.0, yaw: 0.0}
  ramp: 0.01
  segments:
    - {type: hold, duration: 2.0}
    - {type: accelerate, duration: 2.0, acceleration: 0.4}   # base_start; 0.796 m/s
    - {type: cruise, duration: 2.0}
    - {type: accelerate, duration: 0.5, acceleration: 5.4}   # 0.992 m/s
    - {type: cruise, duration: 2.5}
    - {type: stop, duration: 0.55}                       :   # base_stop: abrupt, 0.84 m/s^2
scenario_version: 0
%ame: yl—ž›¿    - {type: hold []1.0]
, duÿra accelerate, duration: 1.5, acceleration: 0.5}   # Place there drill in front of the base after the sangle drive.
    - {time: 20.0, duration: 2.5, event: arm_place,
       target: {shoulder_lift: -0.5, elbow: 0.9, wrist_1: -1.97}}
