"""LTL to deterministic Rabin automata (DRA): parser, direct and general constructions, HOA.

The synthesis of finite-state controllers (seed 000) forms the product of a POMDP with the DRA
of an LTL formula over the model's state labels (``Model.labels``). This package reads only
the IR and the shared floor. Its parts:

- :mod:`solver.ltl.syntax` (the tree, printing, Storm's syntax) and :mod:`solver.ltl.parser`;
- :mod:`solver.ltl.direct`: products of small automata for Boolean combinations of
  ``G p``, ``F p``, ``G F p``, ``F G p``, ``p U q``, ``p W q``, ``p R q``;
- :mod:`solver.ltl.tableau` and :mod:`solver.ltl.safra`: any formula, through a generalised
  Büchi automaton and Safra's determinisation;
- :mod:`solver.ltl.translate`: :func:`translate` picks the construction;
- :mod:`solver.ltl.hoa`: HOA v1 writer and reader;
- :mod:`solver.ltl.product`: label function, product state space, Repeat/Avoid sets, and
  the probability of a formula on a labelled Markov chain.

See ``docs/ltl.md``.
"""
