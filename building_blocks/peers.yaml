# Interaction peers. A peer named in a rule scales the block's interaction probabilities.

Operator0:
  class: Operator
  source: "the typical interaction partner of the user study: no change (factors 1)"
  parameters: {engagement: 1.0, responsiveness: 1.0}

UnknownOperator0:
  class: UnknownOperator
  inherits: Operator0
  comment: A new interaction peer (seed 002 IV.F) engages less readily; answers as usual.
  source: "assumption: a stranger engages 25% less often"
  parameters: {engagement: 0.75}

KnownOperator0:
  class: KnownOperator
  inherits: Operator0
  comment: Someone who has met the robot before.
  source: "assumption: engages 10% more often"
  parameters: {engagement: 1.1}
