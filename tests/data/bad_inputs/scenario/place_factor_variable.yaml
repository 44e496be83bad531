# error: 14:9: unknown variable 'lam' in params.factors (did you mean 'lamp'?)
name: robot
discount: 0.95
variables:
  door: [open, closed]
  lamp: [on, off]
actions: [wait]
ops:
  - function: product
    table: T
    params:
      factors:
        door: identity
        lam: identity
