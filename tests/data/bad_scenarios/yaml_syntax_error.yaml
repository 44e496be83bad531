# error: 3:15: YAML syntax error: mapping values are not allowed here
name: tiger
discount: 0.95: 3
variables: {tiger: [left, right]}
actions: [listen]
