# The default world of `pomdpc do` (seed 003, section 4.7: "Put Rock #12 on the shelf").
#
# A world file says what the robot believes at the start: where the arm stands, the box of
# space it reasons about (cut into cubes), the furniture objects rest on, and the objects by
# their enclosing boxes and physical features. The simulation builds its ground truth from the
# same file. The format, every key, its units and defaults: docs/world-format.md.
#
# Units: metres, kilograms, radians. z is up; the table top is at z = 0.625 and the arm's
# base stands on it at (0, 0, 0.625), facing +x. To write your own world, copy this file and
# keep every object's box on the top of its surface, inside the workspace and clear of the
# other boxes: the loader says where a value is wrong and why.

world: rocks

arm:                                  # a Franka Panda
  base: [0.0, 0.0, 0.625]             # where its base stands
  reach: 0.85                         # ARM-REACH: the hand reaches this far from the shoulder
  shoulder: [0.0, 0.0, 0.958]         # the point reach is measured from (default: base)
  lift_limit: 1.5                     # kg: heavier objects are pushed, not lifted (default 1.5)

workspace:                            # the tessellated space of seed 003, 5.2 (Figure 19)
  min: [-0.2, -0.8, 0.605]            # one corner; z starts one cube below the table top,
  max: [1.0, 0.8, 1.405]              #   so cube faces fall on the top (0.605 + 0.02)
  cell: 0.02                          # edge of a cube (default 0.02)

surfaces:                             # furniture: fixed boxes whose tops objects rest on
  # kind: table | shelf | vehicle | tray | box; center and size (full sides x, y, z) of the box
  table:   {kind: table,   center: [0.4, 0.0, 0.3125],   size: [1.2, 1.6, 0.625]}
  # a board 8.5 cm above the table top, to the arm's right, 0.65 m from its base
  shelf:   {kind: shelf,   center: [0.35, -0.55, 0.72],  size: [0.30, 0.20, 0.02]}
  # a cart standing on the table to the arm's left, its top at z = 0.695
  vehicle: {kind: vehicle, center: [0.35, 0.55, 0.66],   size: [0.25, 0.20, 0.07]}

objects:
  # Every object: class (what nouns refer to), size [length, width, depth] of its enclosing
  # box in decreasing order, on (a surface), at ([x, y] of the box centre, or `unknown`).
  # Optional: yaw (0), pose (lying | standing; lying), weight (0.1 kg), balance (even |
  # uneven), surface (smooth | rough | irregular), pliable (hard | firm | soft), breakable
  # (false), elastic (elastic | plastic), color. Widths stay under 0.07 m: the Panda's jaws
  # open 0.08 m.
  "Rock #12":
    class: rock
    size: [0.06, 0.05, 0.045]
    on: table
    at: [0.55, 0.12]
    yaw: 0.4
    weight: 0.25
    surface: rough
    color: grey
  "Rock #3":                          # the big rock
    class: rock
    size: [0.08, 0.065, 0.05]
    on: table
    at: [0.45, -0.15]
    weight: 0.35
    balance: uneven
    surface: irregular
    color: brown
  "Rock #7":                          # the small rock
    class: rock
    size: [0.045, 0.04, 0.035]
    on: table
    at: [0.60, -0.05]
    yaw: 1.0
    weight: 0.12
    surface: rough
    color: grey
  big bar:
    class: bar
    size: [0.24, 0.05, 0.04]
    on: table
    at: [0.48, 0.25]
    weight: 0.40
    color: red
  small bar:
    class: bar
    size: [0.12, 0.04, 0.03]
    on: table
    at: [0.38, -0.25]
    yaw: 0.3
    weight: 0.15
    color: blue
  cup:
    class: cup
    size: [0.10, 0.065, 0.065]          # standing: 10 cm tall, 6.5 cm across
    pose: standing
    on: table
    at: [0.40, 0.15]
    weight: 0.20
    breakable: true
    color: white
  heavy block:                          # too heavy to lift (over the arm's lift_limit):
    class: block                        #   it is pushed, not carried
    size: [0.10, 0.10, 0.08]
    on: table
    at: [0.62, -0.22]
    weight: 3.0
    color: black

placement:                            # what `--seed K` randomises
  on: table
  region: {min: [0.35, -0.30], max: [0.65, 0.30]}   # box centres are drawn in here
  objects: all                        # every object on the table, or a list of names
  clearance: 0.04                     # free gap kept between boxes (default 0.02)
