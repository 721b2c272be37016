scenario_version: 1
name: k
duration: 1.0
{a: 1}: 2
joints:
  moves:
    - {time: 0.1, duration: 0.2, target: {[shoulder_pan]: 0.1}}
