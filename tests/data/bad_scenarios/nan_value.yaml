# error: 9:21: probability 'value' is NaN (write a number in [0, 1])
name: tiger
discount: 0.95
variables: {tiger: [left, right]}
actions: [listen]
ops:
  - function: set
    table: O
    params: {value: .nan}
