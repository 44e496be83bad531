# error: 9:14: unknown parameter 'valeu' for 'set' (did you mean 'value'?)
name: tiger
discount: 0.95
variables: {tiger: [left, right]}
actions: [listen]
ops:
  - function: set
    table: O
    params: {valeu: 0.5}
