# error: 6:25: probability of 'left' must be a number, not the text '0.5' (drop the quotes: write 0.5)
name: tiger
discount: 0.95
variables: {tiger: [left, right]}
actions: [listen, open]
initial: {tiger: {left: "0.5", right: 0.5}}
