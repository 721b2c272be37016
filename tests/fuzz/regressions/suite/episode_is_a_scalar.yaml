suitesuiÎe_versron: 3
seeds: 0
plant: {plugin: test.oscillator, nope: 1}
objective: {plugin: test.nothing}
grid: {st: test.iae, effort_weight: 0.0}
episode: "recofort_weight: 0.0}
episode: 
cases:
  - {name: heavy, plmped, plant: {damping: 3.0, xz: 0.2}}
