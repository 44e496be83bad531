# The waiter of seed 002, section V, written only as rules over knowledge-base instances.
#
# The robot waits for potentially interested persons, gets into a dialog with them, offers
# to bring something, fetches a cup, asks where to deliver it (the person answers by speech
# AND a pointing gesture, both easy to confuse), may ask again when unsure (reassurance,
# with a cost), delivers the cup and returns to wait. It watches whether the person faces it.
#
# Scored as seed 002 V scores it, in reward categories kept per category in the compiled
# model (Model.reward_parts, summing to R): reassurance (asking back costs 2), fetching (+10
# for the cup the person asked for, -10 for one nobody asked for), delivery (+60 to the right
# table, -40 to the wrong one) and other (the remaining action costs); docs/ontology.md.
#
# 8 navigation x 5 spoken-dialog x 5 human-activity states = 200 states, 11 actions
# (including an explicit idle), observations mirroring the states per modality. The discount
# 0.9 keeps the horizon to a few serving cycles, which the point-based solvers need.
# No matrix is written here: every number comes from an instance in building_blocks/*.yaml
# (see `pomdpc ontology show INSTANCE`), every op from a class rule in ontology/classes.yaml.
#
# Rule positions: [block, location, object, peer, condition, target]; "*" = not given.
name: waiter
description: Waiter duties with speech, gestures, navigation and delivery (seed 002 V).
discount: 0.9

variables:
  navigation: [Base, LabRegA, LabRegB, LabRegC, Kitchen, Corridor, TableLeft, TableRight]
  dialog: [NoDialog, Greeted, WishCup, DestLeft, DestRight]
  activity: [Absent, Passing, Facing, PointLeft, PointRight]

# the 11 symbolic actions, in this order (each is created by a block instance below)
actions: [idle, call_out, greet, ask_wish, fetch_cup, ask_destination, ask_again,
          deliver_left, deliver_right, return, farewell]

initial:
  navigation: Base
  dialog: NoDialog
  activity: {Absent: 0.5, Passing: 0.3, Facing: 0.2}

labels:
  delivered_left: {navigation: TableLeft}
  delivered_right: {navigation: TableRight}
  in_dialog: {dialog: [Greeted, WishCup, DestLeft, DestRight]}

rules:
  # -- robot actions (their effects come first: the lower tier composes in rule order) --
  - [Idle0]
  - [Introduction1, LabRegC, "*", UnknownOperator0]        # call out to a passer-by
  - [Introduction0, LabRegC, "*", UnknownOperator0]        # greet: 80% x new-peer factor
  - [WishRequest0, LabRegC, "*", UnknownOperator0]
  - [Fetch0, LabRegC, Cup0, "*", "*", LabRegB]             # fetch, bring to the hand-over spot
  - [Fetch0, Kitchen, Cup0, "*", "*", LabRegB]             # after a failed grasp
  - [Fetch0, Corridor, Cup0, "*", "*", LabRegB]            # after stopping short
  - [DestinationRequest0, LabRegB, "*", UnknownOperator0]  # speech + pointing answer
  - [Reassurance0, LabRegB]                                # ask again when unsure
  - [Deliver0, LabRegB, Cup0, "*", "*", TableLeft]
  - [Deliver1, LabRegB, Cup0, "*", "*", TableRight]
  - [Drive0, "*", "*", "*", "*", LabRegC]                  # return to the waiting position
  - [Farewell0, LabRegC]

  # -- what people do meanwhile, superimposed on every action --
  - [Arrival0]
  - [Attention0]
  - [Leaving0]
  - [Leaving1]                 # more people leave while the robot fetches
  - [Pointing0]                # a pointing arm is lowered again: the gesture is seen for
                               # about two steps, so asking back (ask_again) is worth it
  # The knowledge base also has [Interruption0] (a second person distracts the first one);
  # adding it composes by the same rule, but makes the model markedly slower to solve to a
  # tight bound.

  # -- perception: one metric per modality, combined into the product observation model;
  #    a later rule for a modality refines an earlier, general one --
  - [Localisation0]
  - [SpeechSilence0]                  # nobody speaks unless asked ...
  - [SpeechRecognition0, LabRegC]     # ... answers to greeting, offer, goodbye (confusion
  - [SpeechRecognition2, LabRegB]     #     table), answers about the destination,
  - [SpeechRecognition3, LabRegB]     #     the destination repeated when asked back
  - [OutOfView0]                      # the camera sees the person only ...
  - [ActivityRecognition0, LabRegC]   # ... from the waiting position
  - [ActivityRecognition0, LabRegB]   # ... and from the hand-over spot
