# error: 10:21: probability 'value' must lie in [0, 1], not -0.2
name: tiger
discount: 0.95
variables: {tiger: [left, right]}
actions: [listen]
ops:
  - function: set
    table: O
    cols: left
    params: {value: -0.2}
