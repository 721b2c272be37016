suite_version: 1
name: empty-case-name
plant: {plugin: test.oscillator, duration: 0.5}
objective: {plugin: test.iae}
cases:
  - {name: "", plant: {mass: 2.0}}
  - {name: heavy, plant: {mass: 10.0}}
