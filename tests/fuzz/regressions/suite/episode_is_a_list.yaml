suite_version: 1
plant: {plugin: test.oscillator}
objective: {plugin: test.iae}
episode: [trial_timeout, 5]
