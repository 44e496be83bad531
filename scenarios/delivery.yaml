# A delivery robot in a four-place corridor, written in lower-tier ops alone (no rules).
#
# The robot carries a parcel from the dock to the office. The office door may be closed:
# the robot cannot pass it until it has opened it, and people close it again now and
# then. Moving drains the battery; the battery is fully observed (a mixed-observability
# variable), the place and the door are sensed with noise. 4 x 2 x 3 x 2 = 48 states.
#
# How the ops superimpose (see docs/lower-tier.md): every action starts as the frame
# axiom (nothing changes); each `effect` op then moves part of the probability mass of the
# rows it selects, in file order, so independent effects (moving, draining the battery, a
# person closing the door) compose without anyone writing a 48 x 48 matrix.
name: delivery
description: A delivery robot that must open a door and keep its battery charged.
discount: 0.95

variables:
  place: [dock, corridor, door, office]       # in order along the corridor
  door: [closed, open]
  battery: {values: [empty, low, full], observed: true}
  parcel: [carried, delivered]
actions: [wait, forward, back, open-door, deliver, charge]
# observations: one per state variable, mirroring its values (the default)
initial:
  place: dock
  door: uniform
  battery: full
  parcel: carried

ops:
  # -- moving: one place along the corridor with probability 0.9, never on an empty battery
  - function: effect
    table: T
    actions: forward
    rows: {place: "dock,corridor", battery: "low,full"}
    params: {effect: {place: {shift: 1}}, probability: 0.9}
  - function: effect
    table: T
    actions: forward
    rows: {place: door, door: open, battery: "low,full"}
    params: {effect: {place: office}, probability: 0.9}
  - function: effect
    table: T
    actions: back
    rows: {place: "corridor,door", battery: "low,full"}
    params: {effect: {place: {shift: -1}}, probability: 0.9}
  - function: effect
    table: T
    actions: back
    rows: {place: office, door: open, battery: "low,full"}
    params: {effect: {place: door}, probability: 0.9}
  # ... and every attempt to move may drain one battery level (composes with the moves above)
  - function: effect
    table: T
    actions: "forward,back"
    rows: {battery: "low,full"}
    params: {effect: {battery: {shift: -1}}, probability: 0.2}

  # -- the door opens for a robot in front of it (70 %)
  - function: effect
    table: T
    actions: open-door
    rows: {place: door, door: closed}
    params: {effect: {door: open}, probability: 0.7}

  # -- handing over the parcel works in the office (95 %)
  - function: effect
    table: T
    actions: deliver
    rows: {place: office, parcel: carried}
    params: {effect: {parcel: delivered}, probability: 0.95}

  # -- the dock charges the battery completely
  - function: frame
    table: T
    actions: charge
    rows: {place: dock}
    params: {effect: {battery: full}}

  # -- people close an open door now and then, whatever the robot does (applied last, so
  #    it composes with every action's own dynamics)
  - function: effect
    table: T
    actions: "*"
    rows: {door: open}
    params: {effect: {door: closed}, probability: 0.05}

  # -- sensing: per-modality similarity metrics, combined into the product observation model
  - function: similarity
    table: O
    params:
      metrics:
        place: {gaussian: 0.5}                 # neighbouring places are confused
        door: [[9, 1], [1, 9]]                 # the door sensor is right 90 % of the time
        battery: identity                      # the battery level is read exactly
        parcel: [[19, 1], [1, 19]]

rewards:
  - {actions: "forward,back,charge", value: -1}
  - {actions: open-door, value: -2}
  - {actions: wait, value: -0.5}
  - {actions: deliver, states: {place: office, parcel: carried}, value: 50}
  - {actions: deliver, states: {place: "dock,corridor,door"}, value: -5}
  - {states: {battery: empty, parcel: carried}, value: -10}

labels:
  delivered: {parcel: delivered}
  in_office: {place: office}
  battery_empty: {battery: empty}

# LTL over the labels (docs/ltl.md), parsed where they are used: pomdpc ltl --model FILE.
specifications:
  deliver_safely: "F delivered & G !battery_empty"   # reach-avoid
  keep_delivering: "G F delivered"
