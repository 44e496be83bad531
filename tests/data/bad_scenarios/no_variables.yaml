# error: 4:12: no variables are defined (define at least one variable)
name: tiger
discount: 0.95
variables: {}
actions: [listen]
