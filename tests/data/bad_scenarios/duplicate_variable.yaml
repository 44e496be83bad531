# error: 6:5: duplicate variable 'door' (first written at line 5)
name: robot
discount: 0.95
variables:
  - {name: door, values: [open, closed]}
  - {name: door, values: [ajar, shut]}
actions: [wait]
