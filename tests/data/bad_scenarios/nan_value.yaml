# error: 9:21: params.value is NaN
name: tiger
discount: 0.95
variables: {tiger: [left, right]}
actions: [listen]
ops:
  - function: set
    table: O
    params: {value: .nan}
