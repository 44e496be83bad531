# error: 10:31: probability 'values' must be a number, not the text '0.15' (drop the quotes: write 0.15)
name: tiger
discount: 0.95
variables: {tiger: [left, right]}
actions: [listen, open]
ops:
  - function: set
    table: O
    params:
      values: [[0.85, 0.15], ["0.15", 0.85]]
