# Manipulation blocks and objects. Grasping itself is a sequenced program behind one symbolic
# action (seed 002 V); only its outcome enters the POMDP.

Fetch0:
  class: Fetch
  comment: >-
    Fetch a cup once the person asked for one (dialog WishCup): +10 when the cup reaches the
    hand-over spot, -10 for fetching a cup nobody asked for.
  source: "seed 002 V (fetching scored by correct and incorrect fulfilment of wishes); the numbers are assumptions: fetching costs 3 (time), 10% of the drives back stop in the corridor, +10 / -10 for a wanted / unwanted cup (a secondary goal, below the delivery's 60 / 40)"
  parameters:
    action: fetch_cup
    condition: {dialog: WishCup}
    cost: 3.0
    glitchProbability: 0.1
    glitchRegion: Corridor
    reward: 10.0
    penalty: 10.0

Deliver0:
  class: Deliver
  comment: The guest follows the cup to the table, leaving the robot's guest area.
  source: "assumption: +60 for a correct delivery, -40 for a wrong one: the primary mission goal dominates the interaction costs (seed 002 IV.E)"
  parameters:
    action: deliver_left
    goal: DestLeft
    wrong: [DestRight]
    reward: 60.0
    penalty: 40.0
    afterwards: {dialog: NoDialog, activity: Absent}
    cost: 1.0

Deliver1:
  inherits: Deliver0
  comment: The same delivery to the other destination.
  parameters: {action: deliver_right, goal: DestRight, wrong: [DestLeft]}

Cup0:
  class: Cup
  source: "assumption: 95% of grasps succeed (the sequencer retries internally)"
  parameters: {storedAt: Kitchen, graspProbability: 0.95}
