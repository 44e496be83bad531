# error: 13:12: probability 'values' must lie in [0, 1], not -0.2
name: tiger
discount: 0.95
variables: {tiger: [left, right]}
actions: [listen, open]
ops:
  - function: set
    table: T
    actions: listen
    params:
      values:
        - [1, 0]
        - [-0.2, 1.2]
