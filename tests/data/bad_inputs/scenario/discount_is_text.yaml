# error: 3:11: discount must be a number, not the text 'high'
name: n
discount: high
variables: {v: [a]}
actions: [go]
