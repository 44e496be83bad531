# Speech confusion counts for the waiter's utterances: said -> {recognised: count}.
# Keys are dialog values (or the utterance texts). Seed 002 IV.C uses experimentally
# acquired tables that include background noise; these counts are ASSUMPTIONS in that
# spirit: the two destination answers differ in one word and confuse most.
NoDialog:  {NoDialog: 80, Greeted: 5, WishCup: 5, DestLeft: 5, DestRight: 5}
Greeted:   {NoDialog: 10, Greeted: 80, WishCup: 4, DestLeft: 3, DestRight: 3}
WishCup:   {NoDialog: 8, Greeted: 4, WishCup: 80, DestLeft: 4, DestRight: 4}
DestLeft:  {NoDialog: 5, Greeted: 2, WishCup: 3, DestLeft: 65, DestRight: 25}
DestRight: {NoDialog: 5, Greeted: 2, WishCup: 3, DestLeft: 25, DestRight: 65}
