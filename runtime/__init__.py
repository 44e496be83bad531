"""What runs a model as a world: today :mod:`runtime.gym` (a Model as a Gymnasium environment).

The robot runtime comes here next: the executive (procedural nets, TOTE loops, world model),
the pybullet scene and the 20 Hz perceive-decide-act loop (see ``docs/architecture.md``).
"""
