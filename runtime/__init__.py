"""What runs a model, or a command, as a world.

* :mod:`runtime.gym`: a compiled Model as a Gymnasium environment;
* the executive layer of seed 003 (``docs/executive.md``): :mod:`runtime.language` (fuzzy
  commands), :mod:`runtime.executive` (skeleton plans, procedural nets, TOTE execution),
  :mod:`runtime.world` (what the robot believes), :mod:`runtime.sim` (the pybullet arm, the
  truth it senses) and :mod:`runtime.system` (a command understood, planned and executed).

The 20 Hz perceive-decide-act loop comes here next (see ``docs/architecture.md``).
"""
