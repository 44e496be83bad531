# error: 9:21: parameter 'value' is infinite
name: tiger
discount: 0.95
variables: {tiger: [left, right]}
actions: [listen, open]
ops:
  - function: add
    table: R
    params: {value: -.inf}
