# error: 12:22: unknown value 'closd' for variable 'door' in params.effect (did you mean 'closed'?)
name: robot
discount: 0.95
variables:
  door: [open, closed]
actions: [close]
ops:
  - function: set
    table: T
    actions: close
    params:
      effect: {door: closd}
      value: 1
