# Human-robot interaction blocks: dialog acts the robot can perform.
# Numbers: seed 002 where it gives them (Introduction0's 80%); every other number is an
# assumption of this knowledge base, chosen to be plausible for a domestic waiter robot and
# marked as such in `source`. Replace them with user-study values when you have them.

Idle0:
  class: Idle
  source: "seed 002 IV.A: idling is a distinct action in every scenario; no cost (assumption)"
  parameters: {action: idle, cost: 0.0}

Introduction0:
  class: Introduction
  source: "seed 002 IV.D: on average 80% of greeted people join the dialog (user study); cost 1 assumed"
  parameters: {action: greet, successProbability: 0.8, cost: 1.0}

Introduction1:
  inherits: Introduction0
  comment: Calling out to a passing person ("Hello, can I help you?") so that they face the robot.
  source: "assumption: half of the passers-by turn to the robot; cheaper than a greeting"
  parameters:
    action: call_out
    condition: {dialog: NoDialog, activity: Passing}
    outcome: {activity: Facing}
    successProbability: 0.5
    cost: 0.5

WishRequest0:
  class: WishRequest
  source: "assumption: 85% of people in a dialog state a wish when offered a drink"
  parameters: {action: ask_wish, successProbability: 0.85, cost: 1.0}

DestinationRequest0:
  class: DestinationRequest
  source: "seed 002 V (ask where to deliver, answered by speech and pointing); 90% answer, both tables equally likely (assumption)"
  parameters:
    action: ask_destination
    condition: {dialog: WishCup, activity: Facing}
    answers:
      left: {effect: {dialog: DestLeft, activity: PointLeft}, share: 0.5}
      right: {effect: {dialog: DestRight, activity: PointRight}, share: 0.5}
    successProbability: 0.9
    cost: 1.0

Reassurance0:
  class: Reassurance
  source: "seed 002 V (the robot may request a destination again); 90% repeat, cost 2 (assumption)"
  parameters:
    action: ask_again
    repeats:
      DestLeft: {activity: PointLeft}
      DestRight: {activity: PointRight}
    repeatProbability: 0.9
    cost: 2.0

Farewell0:
  class: Farewell
  source: "assumption: a goodbye ends the dialog 90% of the time"
  parameters:
    action: farewell
    condition: {dialog: [Greeted, WishCup]}
    successProbability: 0.9
    cost: 0.5
