# error: 9:14: unknown key 'valeu' in the params of 'set' (did you mean 'value'?)
name: tiger
discount: 0.95
variables: {tiger: [left, right]}
actions: [listen]
ops:
  - function: set
    table: O
    params: {valeu: 0.5}
