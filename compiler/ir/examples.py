"""Tiny models for the exporters' doctests (formats.md's running example, the leaky valve).

Examples
--------
>>> m = valve()
>>> m.num_states, m.num_actions, m.num_observations
(2, 2, 2)
"""

from __future__ import annotations

import numpy as np

from compiler.ir.model import Model
from compiler.ir.space import FactoredSpace


def valve() -> Model:
    """States ``ok leaking``, actions ``wait repair``, observations ``dry wet``, b0 (0.8, 0.2).

    Returns
    -------
    Model
        ``wait`` lets an ok valve leak with probability 0.1; ``repair`` (cost 5) fixes it;
        leaking costs 10 per step; the sensor says ``dry`` with 0.8 when ok, 0.3 when leaking.

    Examples
    --------
    >>> float(valve().T[0][0, 1])
    0.1
    """
    return Model(
        FactoredSpace.flat(["ok", "leaking"]),
        FactoredSpace.flat(["wait", "repair"], "act"),
        FactoredSpace.flat(["dry", "wet"], "sensor"),
        [np.array([[0.9, 0.1], [0.0, 1.0]]), np.array([[1.0, 0.0], [1.0, 0.0]])],
        [np.array([[0.8, 0.2], [0.3, 0.7]])] * 2,
        np.array([[0.0, -5.0], [-10.0, -5.0]]),
        b0=[0.8, 0.2],
        discount=0.95,
        name="valve",
    )
