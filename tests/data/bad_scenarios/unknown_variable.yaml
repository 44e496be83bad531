# error: 11:12: unknown variable 'dor' in rows (did you mean 'door'?)
name: robot
discount: 0.95
variables:
  door: [open, closed]
  place: [hall, room]
actions: [wait]
ops:
  - function: set
    table: O
    rows: {dor: open}
    params: {value: 0.25}
