"""Storm's explicit DRN format for a POMDP (``stormpy.build_model_from_drn`` reads it).

Storm's POMDPs observe the *state*: each state carries one observation id. Our
``O[a][s', o]`` is therefore unfolded into product states, in this order:

* state 0, ``init``: its own observation 0 and one action ``start`` that moves by ``b0``;
* ``(s, none)`` for each ``s`` with ``b0(s) > 0``: observation 1 (nothing observed yet);
* ``(s', o)`` for each pair that some ``O[a]`` makes possible, sorted by ``s'`` then ``o``:
  observation ``2 + k`` for the ``k``-th model observation that occurs (Storm numbers
  observations ``0 .. n-1`` and counts ``n``, so unused model observations get no id).

From every ``(s, .)`` state, action ``a`` goes to ``(s', o)`` with probability
``T[a][s, s'] * O[a][s', o]``; every non-initial state offers every action, so states that
share an observation offer the same action labels (``stormpy.pomdp.make_canonic`` needs it).
The reward model ``cost`` holds ``-R(s, a)`` as action rewards (Storm minimises costs; the
``start`` action costs 0). Model labels become state labels of every ``(s, .)`` state.

Action and label names are mangled by :data:`compiler.formats.lexical.DRN_NAMES` (no spaces:
Storm silently cuts a name at one); probabilities are ``repr`` of Python floats (a numpy
scalar's ``np.float64(...)`` spelling makes Storm's parser fail).

Storm's POMDP analyses are undiscounted; the discounted value of a policy can be checked on
its induced DTMC (see the tests).

Examples
--------
>>> from compiler.ir.examples import valve
>>> m = valve()
>>> layout = product_layout(m)
>>> layout.num_states, layout.num_choices, layout.num_observations
(7, 13, 4)
>>> print(to_drn(m).splitlines()[16])
state 1 {1}
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from compiler.atomic import atomic_text
from compiler.formats.lexical import DRN_NAMES
from compiler.formats.preflight import normalised
from compiler.ir.model import Model

START_ACTION = "start"
REWARD_MODEL = "cost"


@dataclass(frozen=True)
class ProductLayout:
    """Which model state and observation each DRN state stands for.

    Attributes
    ----------
    start_states : numpy.ndarray
        Model states of DRN states ``1 .. len(start_states)`` (``(s, none)``).
    pair_states, pair_observations : numpy.ndarray
        Model state and observation of the following ``(s', o)`` DRN states.
    num_actions : int
        Actions offered by every non-initial state.
    """

    start_states: np.ndarray
    pair_states: np.ndarray
    pair_observations: np.ndarray
    num_actions: int

    @property
    def first_pair(self) -> int:
        """DRN id of the first ``(s', o)`` state."""
        return 1 + len(self.start_states)

    @property
    def num_states(self) -> int:
        """DRN states (``@nr_states``)."""
        return self.first_pair + len(self.pair_states)

    @property
    def num_choices(self) -> int:
        """DRN choices (``@nr_choices``): one at ``init``, every action elsewhere."""
        return 1 + (self.num_states - 1) * self.num_actions

    @property
    def used_observations(self) -> np.ndarray:
        """The model observations that occur, in order; ``used[k]`` has Storm id ``2 + k``."""
        return np.unique(self.pair_observations)

    @property
    def num_observations(self) -> int:
        """Distinct observation ids: ``init``, ``none`` and each model observation used."""
        return 2 + len(self.used_observations)

    def model_state(self) -> np.ndarray:
        """Model state of every DRN state (``-1`` for ``init``)."""
        return np.concatenate([[-1], self.start_states, self.pair_states])

    def observation(self) -> np.ndarray:
        """Storm observation id of every DRN state (0 ``init``, 1 none, then ``2 + k``)."""
        ids = 2 + np.searchsorted(self.used_observations, self.pair_observations)
        return np.concatenate([[0], np.ones(len(self.start_states), np.int64), ids])


def product_layout(model: Model) -> ProductLayout:
    """The DRN states of ``model``: ``init``, ``(s, none)`` for b0's support, ``(s', o)`` pairs.

    Parameters
    ----------
    model : Model

    Returns
    -------
    ProductLayout

    Examples
    --------
    >>> from compiler.ir.examples import valve
    >>> layout = product_layout(valve())
    >>> layout.model_state().tolist(), layout.observation().tolist()
    ([-1, 0, 1, 0, 0, 1, 1], [0, 1, 1, 2, 3, 2, 3])
    """
    n_o = model.num_observations
    keys = np.unique(np.concatenate([_pair_keys(o, n_o) for o in model.O]))
    return ProductLayout(
        start_states=np.flatnonzero(model.b0 > 0),
        pair_states=keys // n_o,
        pair_observations=keys % n_o,
        num_actions=model.num_actions,
    )


def _pair_keys(observation_matrix: sp.csr_matrix, n_o: int) -> np.ndarray:
    coo = observation_matrix.tocoo()
    return coo.row.astype(np.int64) * n_o + coo.col


def successors(model: Model, layout: ProductLayout, action: int) -> sp.csr_matrix:
    """``(|S|, #pairs)``: row ``s`` is the distribution over ``(s', o)`` states under ``a``."""
    n_o = model.num_observations
    keys = layout.pair_states * n_o + layout.pair_observations
    coo = model.O[action].tocoo()
    columns = np.searchsorted(keys, _pair_keys(model.O[action], n_o))
    spread = sp.csr_matrix(
        (coo.data, (coo.row, columns)), shape=(model.num_states, len(keys))
    )  # spread[s', pair(s', o)] = O[a][s', o]
    result = sp.csr_matrix(model.T[action] @ spread)
    result.sort_indices()
    return result


def _row_blocks(matrix: sp.csr_matrix, offset: int, header: list[str]) -> list[str]:
    """Per row ``s``: ``header[s]`` followed by the row's ``  j : p`` transition lines."""
    lines = [
        f"\t\t{j} : {p!r}\n"
        for j, p in zip((matrix.indices + offset).tolist(), matrix.data.tolist(), strict=True)
    ]
    ptr = matrix.indptr.tolist()
    return [header[s] + "".join(lines[ptr[s] : ptr[s + 1]]) for s in range(matrix.shape[0])]


def _chunks(model: Model) -> Iterator[str]:
    """The DRN text in pieces (a big product is streamed, never joined in memory)."""
    model = normalised(model, "drn")
    layout = product_layout(model)
    actions = DRN_NAMES.unique(model.actions.names(), {START_ACTION})
    label_names = DRN_NAMES.unique(model.labels, {"init"})
    state_labels = [""] * model.num_states
    for original, mangled in zip(model.labels, label_names, strict=True):
        for s in np.flatnonzero(model.labels[original]).tolist():
            state_labels[s] += " " + mangled

    blocks = []  # blocks[a][s]: the text of action a in any (s, .) state
    for a, name in enumerate(actions):
        costs = (-model.R[:, a] + 0.0).tolist()
        header = [f"\taction {name} [{c!r}]\n" for c in costs]
        blocks.append(_row_blocks(successors(model, layout, a), layout.first_pair, header))
    bodies = ["".join(per_state) for per_state in zip(*blocks, strict=True)]
    del blocks

    yield (
        "// exported by pomdpc: the POMDP with observations folded into states\n"
        "@type: POMDP\n@value_type: double\n@parameters\n\n"
        f"@reward_models\n{REWARD_MODEL}\n"
        f"@nr_states\n{layout.num_states}\n@nr_choices\n{layout.num_choices}\n@model\n"
        f"state 0 {{0}} init\n\taction {START_ACTION} [0.0]\n"
    )
    yield "".join(
        f"\t\t{1 + i} : {float(model.b0[s])!r}\n" for i, s in enumerate(layout.start_states)
    )
    observation = layout.observation().tolist()
    for drn_id, s in enumerate(layout.model_state().tolist()[1:], start=1):
        yield f"state {drn_id} {{{observation[drn_id]}}}{state_labels[s]}\n"
        yield bodies[s]


def to_drn(model: Model) -> str:
    """The DRN text of ``model`` (see the module docstring for the layout).

    Parameters
    ----------
    model : Model
        A well-formed model (checked first).

    Returns
    -------
    str

    Raises
    ------
    compiler.errors.ValidationError
        If a row of T or O is not a distribution.

    Examples
    --------
    >>> from compiler.ir.examples import valve
    >>> m = valve(); successors(m, product_layout(m), 0).toarray()[0].round(2).tolist()
    [0.72, 0.18, 0.03, 0.07]

    Examples
    --------
    >>> from compiler.ir.examples import valve
    >>> [line.strip() for line in to_drn(valve()).splitlines() if "action" in line][:3]
    ['action start [0.0]', 'action wait [0.0]', 'action repair [5.0]']
    """
    return "".join(_chunks(model))


def write(model: Model, path: str | os.PathLike[str]) -> None:
    """Write ``model`` as a Storm DRN POMDP at ``path``, atomically.

    Parameters
    ----------
    model : Model
    path : path-like
        Usually ``OUT/NAME.drn``.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from compiler.ir.space import FactoredSpace
    >>> S = FactoredSpace.flat(["l", "r"]); A = FactoredSpace.flat(["listen"], "act")
    >>> m = Model(S, A, FactoredSpace.flat(["z"], "obs"), [np.eye(2)], [np.ones((2, 1))],
    ...           [[0.0], [0.0]], [0.5, 0.5], 0.9, name="t")
    >>> out = pathlib.Path(tempfile.mkdtemp()) / "t.drn"
    >>> write(m, out); out.read_text().count("state ")
    5
    """
    chunks = _chunks(model)
    first = next(chunks)  # checks the model before any file is created
    with atomic_text(path) as handle:
        handle.write(first)
        handle.writelines(chunks)
