# error: 9:21: probability 'value' must lie in [0, 1], not 1.5
name: tiger
discount: 0.95
variables: {tiger: [left, right]}
actions: [listen]
ops:
  - function: set
    table: T
    params: {value: 1.5}
