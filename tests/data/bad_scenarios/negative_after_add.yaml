# error: 7:5: the T row of action 'listen' from state 'left' gives 'left' the negative probability -0.2; written by 'add' at {file}:7:5, 'add' at {file}:12:5 (probabilities must not be negative: check 'add' ops and 'values' blocks)
name: tiger
discount: 0.95
variables: {tiger: [left, right]}
actions: [listen]
ops:
  - function: add
    table: T
    rows: left
    cols: left
    params: {value: -1.2}
  - function: add
    table: T
    rows: left
    cols: right
    params: {value: 1.2}
  - {function: set, table: O, params: {value: 0.5}}
