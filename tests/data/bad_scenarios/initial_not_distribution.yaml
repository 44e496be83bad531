# error: 7:10: initial belief of 'tiger' sums to 0.9, not 1 (make the probabilities add up)
name: tiger
discount: 0.95
variables: {tiger: [left, right]}
actions: [listen]
initial:
  tiger: {left: 0.5, right: 0.4}
