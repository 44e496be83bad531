# error: 11:22: unknown value 'rooom' for variable 'place' in rows (did you mean 'room'?)
name: robot
discount: 0.95
variables:
  door: [open, closed]
  place: [hall, room]
actions: [wait]
ops:
  - function: set
    table: O
    rows: "open|hall,rooom"
    params: {value: 0.25}
