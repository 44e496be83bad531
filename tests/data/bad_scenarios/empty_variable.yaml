# error: 4:20: variable 'tiger' has no values (list at least one value)
name: tiger
discount: 0.95
variables: {tiger: []}
actions: [listen]
