# error: 9:22: parameter 'factor' must be a number, not the text '2' (drop the quotes: write 2)
name: tiger
discount: 0.95
variables: {tiger: [left, right]}
actions: [listen, open]
ops:
  - function: scale
    table: R
    params: {factor: "2"}
