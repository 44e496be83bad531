# Navigation blocks and the regions of the navigation modality.
# Regions are Location instances: a rule naming one is restricted to the states where the
# location variable (default `navigation`) has the region's value (default its name).

Drive0:
  class: Drive
  comment: Drive to the rule's target region.
  source: "assumption: 5% of drives stop short in LabRegA; cost 1 per drive"
  parameters: {action: return, cost: 1.0, glitchProbability: 0.05, glitchRegion: LabRegA}

# -- regions of the lab flat of seed 002 V (waiter) --
Base:
  class: Region
  comment: Docking position where the robot starts.
LabRegA:
  class: Region
  comment: Passage between the dining area and the kitchen.
LabRegB:
  class: Region
  comment: Hand-over spot beside the guest area (the robot stands here holding an object).
LabRegC:
  class: Region
  comment: Waiting position facing the guest area.
Kitchen:
  class: Region
  comment: Where cups are kept.
Corridor:
  class: Region
  comment: The corridor between kitchen and dining area.
TableLeft:
  class: Region
  comment: The left table (a delivery destination).
TableRight:
  class: Region
  comment: The right table (a delivery destination).

