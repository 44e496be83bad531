# error: 10:38: parameter 'weight' must lie in [0, 1], not 1.5
name: tiger
discount: 0.95
variables: {tiger: [left, right]}
actions: [listen, open]
ops:
  - function: interpolate
    table: R
    actions: open
    params: {toward: listen, weight: 1.5}
