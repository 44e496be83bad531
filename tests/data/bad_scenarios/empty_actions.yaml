# error: 5:10: the list of actions is empty (name at least one action)
name: tiger
discount: 0.95
variables: {tiger: [left, right]}
actions: []
