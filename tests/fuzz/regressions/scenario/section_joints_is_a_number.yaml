scenario_version: 1
name: s
duration: 1.0
joints: 3
