spec_version: 1
plant: &p {plugin: test.oscillator}
objective: *p
controllers: {a: [*p]}
study: [{stage: compare, controllers: [a]}]
