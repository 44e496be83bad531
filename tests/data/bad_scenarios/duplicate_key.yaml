# error: 4:1: duplicate key 'discount' (first written at line 3)
name: tiger
discount: 0.95
discount: 0.9
variables: {tiger: [left, right]}
actions: [listen]
