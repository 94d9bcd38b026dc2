duration: 1
sweep: {seed: {count: 1000000000}}
