suite_version: 3
seeds: 0
plant: {plugin: test.oscillator, nope: 1}
objective: {plugin: test.nothing}
grid: {stiffness: [], mass: soft, zz: [1]}
cases: [{name: a}, {name: a, plant: {mass: -1}}, {plant: 3}]
