# error: 6:3: variable 'battery' is marked observed, but under action 'wait' observation 'open|low' comes from states with battery 'low' ('open|low') and 'full' ('open|full') (observe 'battery' exactly (e.g. an identity metric) or drop 'observed: true')
name: robot
discount: 0.95
variables:
  door: [open, closed]
  battery: {values: [low, full], observed: true}
actions: [wait]
ops:
  - function: similarity
    table: O
    params:
      metrics:
        door: identity
        battery: [[9, 1], [1, 9]]
