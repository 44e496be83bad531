# error: 2:1: the scenario needs a 'discount' (e.g. discount: 0.95)
name: tiger
variables: {tiger: [left, right]}
actions: [listen]
