# error: 7:15: unknown function 'sett' (did you mean 'set'?)
name: tiger
discount: 0.95
variables: {tiger: [left, right]}
actions: [listen]
ops:
  - function: sett
    table: O
    params: {value: 0.5}
