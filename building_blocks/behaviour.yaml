# Human behaviour blocks: what people do on their own during any robot action (seed 002 IV.D).
# All per-step probabilities are assumptions of this knowledge base (one decision step is a
# few seconds of a waiter scenario); seed 002 gives no numbers for them.

Arrival0:
  class: Arrival
  source: "assumption: someone enters the scene in 20% of the steps"
  parameters: {probability: 0.2}

Attention0:
  class: Attention
  source: "assumption: 30% of passers-by turn to face the robot per step"
  parameters: {probability: 0.3}

Leaving0:
  class: Leaving
  source: "assumption: 2% of people leave per step"
  parameters: {probability: 0.02}

Leaving1:
  inherits: Leaving0
  comment: People leave more often while the robot is away fetching something.
  source: "assumption: fetching takes several steps, so 10% leave meanwhile"
  parameters: {probability: 0.1, during: [fetch_cup]}

Pointing0:
  class: Pointing
  source: "assumption: a pointing gesture is held for about two steps"
  parameters: {probability: 0.5}

Interruption0:
  class: Interruption
  source: "seed 002 IV.D (a second person entering changes the first one's intention); 5% per step assumed"
  parameters: {probability: 0.05}
