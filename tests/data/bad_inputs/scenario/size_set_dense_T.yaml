# error: 11:5: op #0 (set T): this op would write 100,000,000 entries; the limit is 20,000,000 (restrict 'rows'/'cols' with a pattern or use an 'effect'; or raise the limit with --max-nonzeros N or POMDPC_MAX_NONZEROS)
name: dense
discount: 0.95
variables:
  a: [a0, a1, a2, a3, a4, a5, a6, a7, a8, a9]
  b: [b0, b1, b2, b3, b4, b5, b6, b7, b8, b9]
  c: [c0, c1, c2, c3, c4, c5, c6, c7, c8, c9]
  d: [d0, d1, d2, d3, d4, d5, d6, d7, d8, d9]
actions: [go]
ops:
  - {function: set, table: T, rows: '*', cols: '*', params: {value: 0.0001}}
