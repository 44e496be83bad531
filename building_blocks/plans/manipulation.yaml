# Skeleton plans of the manipulation domain (seed 003 sections 3-4, the sample scenario of 4.7:
# "Put Rock #12 on the shelf"). The format is docs/plan-format.md; every name below is checked
# when the file is loaded (runtime.executive.load_plans).
#
# Conventions of the robot (runtime/sim implements them): the hand points down; at yaw 0 the
# jaws close along global y, so hand yaw = object yaw grasps the object across its width; the
# hand's position is the grasp point between the fingertips; the Panda's jaws open 0.08 m at
# most. Positions are the centres of the objects' boxes (what LOCATION and FREE_SPOT give), so
# a hand at LOCATION(OBJ) holds the object at its centre (a standing object is held GRIP(OBJ)
# above its centre). Speeds in m/s, jaw rates in m/s, turn rates in rad/s, forces in N: first
# guesses, tuned against pybullet by the lead.

plans:
  # -- the command ---------------------------------------------------------------------------
  PUT:
    args: [OBJ, DEST, "TARGET = FREE_SPOT(DEST, OBJ)"]
    goal: "PUT {OBJ} ON {DEST}"
    while:                                    # the top node's monitors are global (4.4)
      - "ARM_REACH(HAND) if-fail fail 'the hand reached the limit of the arm'"
    needs:                                    # plan-time execution (4.5.1)
      "LOCATION(OBJ)": "LOCATE(OBJ)"
    subplans:
      - if: NOT ROOM(DEST, OBJ)
        then: ["ask 'There is no room on the {DEST}: where should I put {OBJ}?'"]
      - if: NOT ARM_REACH(LOCATION(OBJ))
        then: ["fail 'the arm cannot reach {OBJ}'"]
      - if: HEAVY(OBJ)                         # context dependency (3.4)
        then: ["PUSH(OBJ, DEST, TARGET)"]
        else: ["TRANSFER(OBJ, DEST, TARGET)"]

  TRANSFER:
    args: [OBJ, DEST, TARGET]
    goal: "TRANSFER {OBJ}"
    subplans:
      - PICKUP(OBJ)
      - "CARRY(OBJ, DEST, TARGET)"
      - "PUTDOWN(OBJ, DEST, TARGET)"
    changes: ["SETLOC(OBJ, TARGET)"]          # WMSETLOC of section 3.3
    features: {moves: OBJ, lifts: true}

  # -- picking up ----------------------------------------------------------------------------
  PICKUP:
    args: [OBJ]
    goal: "PICKUP {OBJ}"
    needs:                                    # after a drop the location is unknown
      "LOCATION(OBJ)": "LOCATE(OBJ)"
    subplans:
      - if: NOT ARM_REACH(LOCATION(OBJ))
        then: ["fail 'the arm cannot reach {OBJ}'"]
      - OPEN(MIN(GRASP_SPAN(OBJ) + 0.025, 0.078))   # wide enough, no wider: neighbours are near
      - APPROACH(OBJ)
      - ALIGN(OBJ)
      - DESCEND(OBJ)
      - GRASP(OBJ)
      - LIFT(OBJ)
    changes: [SETHELD(OBJ)]

  OPEN:
    args: [W]
    goal: "open the jaws to {W}"
    primitive: OPEN_JAWS(0.05)
    until: "GAP >= W then done"
    if-fail: "fail 'the jaws did not open'"
    default-end: "ELAPSED > 4 then fail 'the jaws did not open'"

  APPROACH:
    args: [OBJ]
    goal: "approach {OBJ} from above"
    primitive: "MOVE_TO(SAFE_APPROACH(HAND, ABOVE(LOCATION(OBJ), 0.10), OBJ), 0.2)"
    until: "ARRIVED(0.005) then done"
    if-fail: "fail 'the arm did not move'"
    default-end: "ELAPSED > 20 then fail 'did not get above {OBJ}'"

  ALIGN:
    args: [OBJ]
    goal: "turn the hand to {OBJ}"
    primitive: "ORIENT(GRASP_YAW(OBJ), 1.0)"      # across the width, or the length if need be
    until: "ABS(HAND_YAW - GRASP_YAW(OBJ)) < 0.02 then done"
    if-fail: "fail 'the wrist did not turn'"
    default-end: "ELAPSED > 6 then fail 'the wrist did not turn'"

  DESCEND:                                    # execution-time branching (4.6)
    args: [OBJ]
    goal: "descend to {OBJ}"
    alternatives:
      - when: STANDING(OBJ)                   # grasp a standing object high on its length
        subplans: ["LOWER(OBJ, ABOVE(LOCATION(OBJ), GRIP(OBJ)))"]
      - when: true
        subplans: ["LOWER(OBJ, LOCATION(OBJ))"]

  LOWER:
    args: [OBJ, P]
    goal: "lower the hand around {OBJ}"
    primitive: "MOVE_TO(P, 0.05)"
    until: "ARRIVED(0.004) then done"
    while: "NOT SEES('ahead', 0.005) if-fail fail 'the hand would hit {OBJ}'"
    if-fail: "fail 'the arm did not move'"
    default-end: "ELAPSED > 10 then fail 'did not reach {OBJ}'"

  GRASP:
    args: [OBJ]
    goal: "grasp {OBJ}"
    primitive: "CLOSE_JAWS(0.05, 20)"
    until: "JAW_FORCE > 15 AND HOLDING then SETHELD(OBJ); done"    # a firm grip (the force cap is 20 N)
    default-end: "GAP < 0.005 then fail 'closed on nothing'"

  LIFT:
    args: [OBJ]
    goal: "lift {OBJ}"
    primitive: "MOVE_TO(ABOVE(HAND, 0.05), 0.1)"
    until: "ARRIVED(0.005) then done"
    while: "HOLDING if-fail DROPPED(OBJ); plan PICKUP(OBJ)"   # slipped: pick it up again
    if-fail: "fail 'the arm did not lift'"
    default-end: "ELAPSED > 6 then fail 'did not lift {OBJ}'"

  # -- carrying ------------------------------------------------------------------------------
  CARRY:
    args: [OBJ, DEST, TARGET]
    goal: "CARRY {OBJ} to {DEST}"
    while:                                    # wider scope (4.4), execution-time planning (4.5.2)
      - "HOLDING if-fail DROPPED(OBJ); plan PICKUP(OBJ)"
    subplans:
      - RAISE(OBJ)
      - "TRAVEL(OBJ, TARGET)"

  RAISE:
    args: [OBJ]
    goal: "raise {OBJ}"
    primitive: "MOVE_TO(ABOVE(HAND, 0.10), 0.15)"
    until: "ARRIVED(0.005) then done"
    if-fail: "fail 'the arm did not rise'"
    default-end: "ELAPSED > 6 then fail 'did not raise {OBJ}'"

  TRAVEL:
    args: [OBJ, TARGET]
    goal: "move {OBJ} above its place"
    primitive: "MOVE_TO(SAFE_TRAJEC(HAND, ABOVE(TARGET, GRIP(OBJ) + 0.03), OBJ), 0.2)"
    until: "ARRIVED(0.005) then done"
    if-fail: "fail 'the arm did not move'"
    default-end: "ELAPSED > 30 then fail 'did not get above the place'"

  # -- putting down --------------------------------------------------------------------------
  PUTDOWN:
    args: [OBJ, DEST, TARGET]
    goal: "PUTDOWN {OBJ} on {DEST}"
    subplans:
      - "PLACE(OBJ, TARGET)"
      - RELEASE(OBJ)
      - RETRACT()
    changes: ["CLEARHELD()", "SETLOC(OBJ, TARGET)"]

  PLACE:
    args: [OBJ, TARGET]
    goal: "lower {OBJ} onto its place"
    primitive: "MOVE_TO(ABOVE(TARGET, GRIP(OBJ)), 0.05)"
    until: "ARRIVED(0.004) then done"
    while: "HOLDING if-fail DROPPED(OBJ); plan PICKUP(OBJ)"   # then lower it again
    if-fail: "done"                           # resting on the surface a little early
    default-end: "ELAPSED > 10 then fail 'did not reach the place'"

  RELEASE:
    args: [OBJ]
    goal: "let go of {OBJ}"
    primitive: OPEN_JAWS(0.05)
    # open clear of the object before the hand rises, or a finger may drag it along
    until: "NOT HOLDING AND GAP >= MIN(GRASP_SPAN(OBJ) + 0.015, 0.078) then CLEARHELD(); SETLOC(OBJ, ABOVE(HAND, -GRIP(OBJ))); done"
    default-end: "ELAPSED > 4 then fail 'the jaws did not let go of {OBJ}'"

  RETRACT:
    goal: "retract the hand"
    primitive: "MOVE_TO(ABOVE(HAND, 0.08), 0.15)"
    until: "ARRIVED(0.005) then done"
    if-fail: "done"                           # nothing to do if the arm is at its limit
    default-end: "ELAPSED > 6 then done"

  # -- heavy objects are pushed along their surface -------------------------------------------
  PUSH:
    args: [OBJ, DEST, TARGET]
    goal: "PUSH {OBJ} to {DEST}"
    subplans:
      - if: ON(OBJ) != DEST
        then: ["fail '{OBJ} is too heavy to lift onto the {DEST}: it can only be pushed along its surface'"]
      - FIST()
      - "BEHIND(OBJ, LOCATION(OBJ) - (LENGTH(OBJ) / 2 + 0.04) * UNIT(TARGET - LOCATION(OBJ)))"
      - "SHOVE(OBJ, TARGET - (LENGTH(OBJ) / 2 + 0.01) * UNIT(TARGET - LOCATION(OBJ)), TARGET)"
      - RETRACT()
    changes: ["SETLOC(OBJ, TARGET)"]
    features: {moves: OBJ, lifts: false}

  FIST:
    goal: "close the jaws"
    primitive: "CLOSE_JAWS(0.05, 20)"
    until: "GAP < 0.005 then done"
    default-end: "ELAPSED > 4 then done"

  BEHIND:
    args: [OBJ, P]
    goal: "go behind {OBJ}"
    primitive: "MOVE_TO(SAFE_APPROACH(HAND, P, OBJ), 0.2)"
    until: "ARRIVED(0.005) then done"
    if-fail: "fail 'the arm did not move'"
    default-end: "ELAPSED > 20 then fail 'did not get behind {OBJ}'"

  SHOVE:
    args: [OBJ, P, TARGET]
    goal: "push {OBJ} along the surface"
    primitive: "MOVE_TO(P, 0.05)"
    until: "ARRIVED(0.005) then SETLOC(OBJ, TARGET); done"
    if-fail: "fail '{OBJ} did not move'"
    default-end: "ELAPSED > 20 then fail 'did not push {OBJ} far enough'"

  # -- surveillance (plan-time execution, 4.5.1) ------------------------------------------------
  # The `ahead` ray looks down from the palm, PALM metres above the grasp point (the sim's
  # PALM_OFFSET). The hand scans 2 cm above the object's height over a square around where the
  # object was last seen, until the ray meets something higher than half the object's height
# where no other known object stands;
  # then three chords (along x, y, x) through the point found centre the estimate: each chord
  # goes to one side, sweeps back until the ray meets the object, goes to the other side and
  # sweeps back again, and the midpoint of the two edges is the new estimate.
  LOCATE:
    args: [OBJ, "AROUND = LAST_SEEN(OBJ)", "HALF = 0.10", "PALM = 0.038"]
    goal: "LOCATE {OBJ}"
    subplans:
      - "SCAN(OBJ, AROUND, HALF, PALM, SCAN_HEIGHT(OBJ, AROUND, HALF))"
      - "CHORD(OBJ, [1, 0, 0], PALM)"
      - "CHORD(OBJ, [0, 1, 0], PALM)"
      - "CHORD(OBJ, [1, 0, 0], PALM)"

  SCAN:
    args: [OBJ, AROUND, HALF, PALM, H]
    goal: "scan for {OBJ} with the ahead sensor"
    primitive: "MOVE_TO(SCAN_PATH(AROUND, HALF, H, 0.02), 0.15)"
    until: "SEES_OBJECT(OBJ, PALM) then SETFACT(OBJ, 'mid', HAND); FOUND(OBJ, HAND); done"
    if-fail: "fail 'the arm did not move'"
    default-end: "ARRIVED(0.005) then fail 'did not find {OBJ}'"

  CHORD:
    args: [OBJ, DIR, PALM]
    goal: "centre on {OBJ}"
    subplans:
      - "SIDE(OBJ, -1 * DIR)"
      - "SWEEP_IN(OBJ, DIR, PALM)"
      - "SIDE(OBJ, DIR)"
      - "SWEEP_BACK(OBJ, -1 * DIR, PALM)"

  SIDE:                                       # beside the estimate, beyond the object's reach
    args: [OBJ, DIR]
    goal: "move beside {OBJ}"
    primitive: "MOVE_TO(FACT(OBJ, 'mid') + (LENGTH(OBJ) / 2 + 0.03) * DIR, 0.15)"
    until: "ARRIVED(0.003) then done"
    if-fail: "fail 'the arm did not move'"
    default-end: "ELAPSED > 10 then fail 'did not get beside {OBJ}'"

  SWEEP_IN:                                   # toward the other side: the first edge
    args: [OBJ, DIR, PALM]
    goal: "sweep over {OBJ}"
    primitive: "MOVE_TO(FACT(OBJ, 'mid') + (LENGTH(OBJ) / 2 + 0.03) * DIR, 0.05)"
    until: "SEES_OBJECT(OBJ, PALM) then SETFACT(OBJ, 'edge', HAND); done"
    if-fail: "fail 'the arm did not move'"
    default-end: "ARRIVED(0.003) then fail 'lost sight of {OBJ}'"

  SWEEP_BACK:                                 # back: the second edge; the midpoint is the estimate
    args: [OBJ, DIR, PALM]
    goal: "sweep back over {OBJ}"
    primitive: "MOVE_TO(FACT(OBJ, 'mid') + (LENGTH(OBJ) / 2 + 0.03) * DIR, 0.05)"
    until: "SEES_OBJECT(OBJ, PALM) then SETFACT(OBJ, 'mid', (FACT(OBJ, 'edge') + HAND) / 2); FOUND(OBJ, (FACT(OBJ, 'edge') + HAND) / 2); done"
    if-fail: "fail 'the arm did not move'"
    default-end: "ARRIVED(0.003) then fail 'lost sight of {OBJ}'"
