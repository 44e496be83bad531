"""Tiny hand-built models that the doctests, the tests and quick experiments share.

:func:`tiger` (the classic, with its optimal value :data:`TIGER_VALUE`), :func:`valve`
(formats.md's running example, the leaky valve), :func:`doorbell` and :func:`random_model`.

Examples
--------
>>> m = tiger()
>>> m.num_states, m.num_actions, m.num_observations, m.discount
(2, 3, 2, 0.95)
>>> valve().num_states
2
"""

from __future__ import annotations

import numpy as np

from compiler.ir.model import Model
from compiler.ir.space import FactoredSpace

#: Optimal value of the uniform start belief of :func:`tiger` (discount 0.95).
TIGER_VALUE = 19.3711


def tiger(discount: float = 0.95, listen_accuracy: float = 0.85) -> Model:
    """The classic tiger problem (Kaelbling, Littman & Cassandra 1998), as in ``Tiger.pomdp``.

    Parameters
    ----------
    discount : float
        Discount factor.
    listen_accuracy : float
        Probability of hearing the tiger behind the correct door.

    Returns
    -------
    Model

    Examples
    --------
    >>> tiger().R.tolist()
    [[-1.0, -100.0, 10.0], [-1.0, 10.0, -100.0]]
    """
    states = FactoredSpace.flat(["tiger-left", "tiger-right"])
    actions = FactoredSpace.flat(["listen", "open-left", "open-right"], "action")
    observations = FactoredSpace.flat(["tiger-left", "tiger-right"], "observation")
    stay, reset = np.eye(2), np.full((2, 2), 0.5)
    hear = np.array(
        [[listen_accuracy, 1 - listen_accuracy], [1 - listen_accuracy, listen_accuracy]]
    )
    rewards = np.array([[-1.0, -100.0, 10.0], [-1.0, 10.0, -100.0]])
    return Model(
        states,
        actions,
        observations,
        [stay, reset, reset],
        [hear, reset, reset],
        rewards,
        b0=np.array([0.5, 0.5]),
        discount=discount,
        name="tiger",
    )


def random_model(
    num_states: int,
    num_actions: int,
    num_observations: int,
    *,
    seed: int = 0,
    discount: float = 0.9,
) -> Model:
    """A random dense POMDP (for property tests against exact value iteration).

    Examples
    --------
    >>> m = random_model(3, 2, 2, seed=1)
    >>> bool(np.allclose(m.T[0].sum(axis=1), 1.0))
    True
    """
    rng = np.random.default_rng(seed)
    transitions = [
        rng.dirichlet(np.ones(num_states) * 0.5, size=num_states) for _ in range(num_actions)
    ]
    observation_rows = [
        rng.dirichlet(np.ones(num_observations) * 0.5, size=num_states) for _ in range(num_actions)
    ]
    rewards = rng.uniform(-1.0, 1.0, size=(num_states, num_actions))
    return Model(
        FactoredSpace.flat([f"s{i}" for i in range(num_states)]),
        FactoredSpace.flat([f"a{i}" for i in range(num_actions)], "action"),
        FactoredSpace.flat([f"o{i}" for i in range(num_observations)], "observation"),
        transitions,
        observation_rows,
        rewards,
        b0=rng.dirichlet(np.ones(num_states)),
        discount=discount,
        name=f"random{num_states}",
    )


def doorbell(discount: float = 0.95, ring_if_present: float = 1.0) -> Model:
    """A robot at a door that waits for visitors: the smallest model with belief loops.

    A visitor arrives with probability 0.2 per step and rings (always, by default); nobody
    rings when nobody is there. Waiting while someone is at the door costs 1, opening pays 5
    when someone is there and costs 2 otherwise, and lets the visitor in. From "nobody there",
    waiting and hearing nothing, or opening, lead back to "nobody there": the belief loops.

    Examples
    --------
    >>> m = doorbell()
    >>> m.T[0].toarray().tolist()
    [[0.8, 0.2], [0.0, 1.0]]
    """
    states = FactoredSpace.flat(["nobody", "visitor"])
    actions = FactoredSpace.flat(["wait", "open"], "action")
    observations = FactoredSpace.flat(["quiet", "ring"], "observation")
    wait = np.array([[0.8, 0.2], [0.0, 1.0]])
    let_in = np.array([[1.0, 0.0], [1.0, 0.0]])
    hear = np.array([[1.0, 0.0], [1.0 - ring_if_present, ring_if_present]])
    silence = np.array([[1.0, 0.0], [1.0, 0.0]])
    rewards = np.array([[0.0, -2.0], [-1.0, 5.0]])
    return Model(
        states,
        actions,
        observations,
        [wait, let_in],
        [hear, silence],
        rewards,
        b0=np.array([1.0, 0.0]),
        discount=discount,
        name="doorbell",
    )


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
