# error: 7:5: the O row of action 'listen' at end state 'left' sums to 0.95, not 1; written by 'set' at {file}:7:5 (fix the values or add a 'normalize' op after them)
name: tiger
discount: 0.95
variables: {tiger: [left, right]}
actions: [listen]
ops:
  - function: set
    table: O
    params:
      values: [[0.85, 0.10], [0.15, 0.85]]
