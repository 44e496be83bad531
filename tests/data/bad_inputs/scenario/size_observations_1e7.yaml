# error: 8:3: the observation space has 10,000,000 observations (7 variables); the limit is 1,000,000 (raise it with --max-states N or POMDPC_MAX_STATES)
name: noisy
discount: 0.95
variables:
  door: [open, shut]
actions: [look]
observations:
  z0: [z0v0, z0v1, z0v2, z0v3, z0v4, z0v5, z0v6, z0v7, z0v8, z0v9]
  z1: [z1v0, z1v1, z1v2, z1v3, z1v4, z1v5, z1v6, z1v7, z1v8, z1v9]
  z2: [z2v0, z2v1, z2v2, z2v3, z2v4, z2v5, z2v6, z2v7, z2v8, z2v9]
  z3: [z3v0, z3v1, z3v2, z3v3, z3v4, z3v5, z3v6, z3v7, z3v8, z3v9]
  z4: [z4v0, z4v1, z4v2, z4v3, z4v4, z4v5, z4v6, z4v7, z4v8, z4v9]
  z5: [z5v0, z5v1, z5v2, z5v3, z5v4, z5v5, z5v6, z5v7, z5v8, z5v9]
  z6: [z6v0, z6v1, z6v2, z6v3, z6v4, z6v5, z6v6, z6v7, z6v8, z6v9]
