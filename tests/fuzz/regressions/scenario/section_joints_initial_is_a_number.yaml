scenario_version: 1
name: s
duration: 1.0
joints: {initial: 5}
