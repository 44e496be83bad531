# error: 4:21: value 'left|right' of variable 'tiger' contains '|' ('|' is reserved for patterns: choose another name)
name: tiger
discount: 0.95
variables: {tiger: [left|right, other]}
actions: [listen]
