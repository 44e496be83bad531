# error: 9:21: probability 'value' must be a number, not the text '0.5' (drop the quotes: write 0.5)
name: tiger
discount: 0.95
variables: {tiger: [left, right]}
actions: [listen, open]
ops:
  - function: set
    table: O
    params: {value: "0.5"}
