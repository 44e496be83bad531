# error: 7:28: reward value must be a number, not the text '-1' (drop the quotes: write -1)
name: tiger
discount: 0.95
variables: {tiger: [left, right]}
actions: [listen, open]
rewards:
  - {actions: open, value: "-1"}
