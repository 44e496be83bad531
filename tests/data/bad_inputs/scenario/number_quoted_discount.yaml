# error: 3:11: discount must be a number, not the text '0.95' (drop the quotes: write 0.95)
name: tiger
discount: "0.95"
variables: {tiger: [left, right]}
actions: [listen]
