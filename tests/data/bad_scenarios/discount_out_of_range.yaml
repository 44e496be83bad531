# error: 3:11: discount must lie in [0, 1], not 1.5
name: tiger
discount: 1.5
variables: {tiger: [left, right]}
actions: [listen]
