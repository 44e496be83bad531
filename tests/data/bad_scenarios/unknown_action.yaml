# error: 9:14: unknown value 'lisen' for variable 'action' in actions (did you mean 'listen'?)
name: tiger
discount: 0.95
variables: {tiger: [left, right]}
actions: [listen, open]
ops:
  - function: set
    table: O
    actions: lisen
    params: {value: 0.5}
