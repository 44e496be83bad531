# error: 25:9: unknown surface 'tabel' for object 'Rock #12' (did you mean 'table'?)
# The smallest world: one rock on the table and the shelf to put it on (for quick tests).
# The format: docs/world-format.md; the default world, commented key by key: rocks.yaml.

world: one_rock

arm:
  base: [0.0, 0.0, 0.625]
  reach: 0.85
  shoulder: [0.0, 0.0, 0.958]

workspace:
  min: [-0.2, -0.8, 0.605]
  max: [1.0, 0.8, 1.405]
  cell: 0.02

surfaces:
  table: {kind: table, center: [0.4, 0.0, 0.3125], size: [1.2, 1.6, 0.625]}
  shelf: {kind: shelf, center: [0.35, -0.55, 0.72], size: [0.30, 0.20, 0.02]}

objects:
  "Rock #12":
    class: rock
    size: [0.06, 0.05, 0.045]
    on: tabel
    at: [0.55, 0.12]
    yaw: 0.4
    weight: 0.25
    surface: rough
    color: grey

placement:
  on: table
  region: {min: [0.40, -0.20], max: [0.60, 0.20]}
  objects: all
  clearance: 0.04
