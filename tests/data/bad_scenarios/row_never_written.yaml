# error: 2:1: the O row of action 'listen' at end state 'left' sums to 0, not 1; no op writes it; 1 more O rows are off (add ops for it, or a 'normalize' op)
name: tiger
discount: 0.95
variables: {tiger: [left, right]}
actions: [listen]
