# error: 9:11: unknown value 'lefft' for variable 'tiger' in rows (did you mean 'left'?)
name: tiger
discount: 0.95
variables: {tiger: [left, right]}
actions: [listen]
ops:
  - function: set
    table: O
    rows: lefft
    params: {value: 0.5}
