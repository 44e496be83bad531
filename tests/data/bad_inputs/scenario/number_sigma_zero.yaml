# error: 9:34: parameter 'sigma' must be greater than 0, not 0
name: robot
discount: 0.95
variables: {x: [a, b, c]}
actions: [go]
ops:
  - function: gaussian
    table: T
    params: {variable: x, sigma: 0}
