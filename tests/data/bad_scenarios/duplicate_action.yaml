# error: 5:19: duplicate action 'listen' (first written at line 5)
name: tiger
discount: 0.95
variables: {tiger: [left, right]}
actions: [listen, listen]
