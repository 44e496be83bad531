# error: 13:9: unknown variable 'dor' in params.metrics (did you mean 'door'?)
name: robot
discount: 0.95
variables:
  door: [open, closed]
actions: [wait]
ops:
  - function: similarity
    table: O
    params:
      metrics:
        door: identity
        dor: [[9, 1], [1, 9]]
