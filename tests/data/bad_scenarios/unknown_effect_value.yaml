# error: 11:31: unknown value 'Greted' for variable 'dialog' in params.effect (did you mean 'Greeted'?)
name: greeter
discount: 0.95
variables:
  place: [hall, room]
  dialog: [Facing, Greeted]
actions: [greet]
ops:
  - function: effect
    table: T
    params: {effect: {dialog: Greted}, probability: 0.8}
