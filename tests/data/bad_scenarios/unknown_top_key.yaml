# error: 3:1: unknown key 'discont' in the scenario (did you mean 'discount'?)
name: tiger
discont: 0.95
variables: {tiger: [left, right]}
actions: [listen]
