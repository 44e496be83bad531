# error: 11:50: parameter 'factors' must be a number, not the text '1' (drop the quotes: write 1)
name: robot
discount: 0.95
variables: {door: [open, closed]}
actions: [wait]
ops:
  - function: product
    table: T
    params:
      factors:
        door: {open: {open: 1}, closed: {closed: "1"}}
