# Speech confusion counts of the waiter's destination repeated on request (reassurance):
# said -> {recognised: count}. ASSUMPTIONS in the spirit of seed 002 IV.C: asked back, the
# person repeats slowly and stresses the word that differs, so the destinations confuse less
# (85 : 8 instead of the first answer's 65 : 25 in waiter_speech_confusion.yaml).
NoDialog:  {NoDialog: 80, Greeted: 5, WishCup: 5, DestLeft: 5, DestRight: 5}
Greeted:   {NoDialog: 10, Greeted: 80, WishCup: 4, DestLeft: 3, DestRight: 3}
WishCup:   {NoDialog: 8, Greeted: 4, WishCup: 80, DestLeft: 4, DestRight: 4}
DestLeft:  {NoDialog: 4, Greeted: 1, WishCup: 2, DestLeft: 85, DestRight: 8}
DestRight: {NoDialog: 4, Greeted: 1, WishCup: 2, DestLeft: 8, DestRight: 85}
