scenario_version: 1
name: refused
duration: 1e9
base:
  segments:
    - {type: hold, duration: 2.0}
    - {type: hold, duration: -3.0}
joints:
  moves:
    - {time: 2.0, duration: -1.0, target: {elbow: 1.0}}
