# error: 7:5: this alias repeats a value it is part of (an endless value) (anchor a value and use its alias outside it)
name: tiger
discount: 0.95
variables: {tiger: [left, right]}
actions: [listen, open]
ops: &ops
  - *ops
