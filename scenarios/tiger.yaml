# The tiger problem (Kaelbling, Littman and Cassandra, 1998), written in the pomdpc DSL.
#
# A tiger hides behind one of two doors, a reward behind the other. Listening costs 1 and
# hears the tiger on the correct side 85% of the time; opening the tiger's door costs 100,
# the other door pays 10. Opening either door starts the problem over with the tiger placed
# at random. This file compiles to exactly the numbers of the classic Tiger.pomdp.
name: tiger
description: The classic tiger problem (two doors, listen or open), discount 0.95.
discount: 0.95

variables:
  tiger: [tiger-left, tiger-right]
actions: [listen, open-left, open-right]
observations: [obs-left, obs-right]
initial: uniform

ops:
  # Listening leaves the tiger where it is: that is T's default (the frame axiom), so
  # only opening a door needs an op: the tiger is placed behind either door at random.
  - function: set
    table: T
    actions: [open-left, open-right]
    params: {value: 0.5}
  # Listening hears the correct side with probability 0.85.
  - function: set
    table: O
    actions: listen
    params:
      values:
        - [0.85, 0.15]   # tiger-left:  obs-left, obs-right
        - [0.15, 0.85]   # tiger-right: obs-left, obs-right
  # After opening a door nothing is heard that tells the sides apart.
  - function: set
    table: O
    actions: [open-left, open-right]
    params: {value: 0.5}

rewards:
  - {actions: listen, value: -1}
  - {actions: open-left, states: tiger-left, value: -100}
  - {actions: open-left, states: tiger-right, value: 10}
  - {actions: open-right, states: tiger-left, value: 10}
  - {actions: open-right, states: tiger-right, value: -100}

labels:
  tiger_left: tiger-left
  tiger_right: tiger-right
