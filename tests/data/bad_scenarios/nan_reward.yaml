# error: 6:36: reward value is NaN
name: tiger
discount: 0.95
variables: {tiger: [left, right]}
actions: [listen]
rewards: [{actions: listen, value: .NaN}]
