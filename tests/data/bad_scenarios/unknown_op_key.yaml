# error: 9:5: unknown key 'param' in an op (did you mean 'params'?)
name: tiger
discount: 0.95
variables: {tiger: [left, right]}
actions: [listen]
ops:
  - function: set
    table: O
    param: {value: 0.5}
