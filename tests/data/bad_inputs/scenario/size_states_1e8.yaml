# error: 5:3: the state space has 100,000,000 states (8 variables); the limit is 1,000,000 (raise it with --max-states N or POMDPC_MAX_STATES)
name: big
discount: 0.95
variables:
  a: [a0, a1, a2, a3, a4, a5, a6, a7, a8, a9]
  b: [b0, b1, b2, b3, b4, b5, b6, b7, b8, b9]
  c: [c0, c1, c2, c3, c4, c5, c6, c7, c8, c9]
  d: [d0, d1, d2, d3, d4, d5, d6, d7, d8, d9]
  e: [e0, e1, e2, e3, e4, e5, e6, e7, e8, e9]
  f: [f0, f1, f2, f3, f4, f5, f6, f7, f8, f9]
  g: [g0, g1, g2, g3, g4, g5, g6, g7, g8, g9]
  h: [h0, h1, h2, h3, h4, h5, h6, h7, h8, h9]
actions: [go]
