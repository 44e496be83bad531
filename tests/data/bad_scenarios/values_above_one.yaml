# error: 10:17: probability 'values' must lie in [0, 1], not 1.15
name: tiger
discount: 0.95
variables: {tiger: [left, right]}
actions: [listen]
ops:
  - function: set
    table: O
    params:
      values: [[1.15, -0.15], [0.15, 0.85]]
