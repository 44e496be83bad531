# error: 4:27: duplicate value 'left' of variable 'tiger' (first written at line 4)
name: tiger
discount: 0.95
variables: {tiger: [left, left]}
actions: [listen]
