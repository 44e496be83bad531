# error: 7:30: reward value is NaN
name: tiger
discount: 0.95
variables: {tiger: [left, right]}
actions: [listen, open]
rewards:
  - {actions: listen, value: .nan}
