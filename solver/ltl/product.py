"""The product of a labelled model with a DRA: labels, state space, Repeat/Avoid, Markov chains.

The automaton reads the label of every state the model enters, the initial one included:
the product starts in ``(s, delta(q0, L(s)))`` for ``s`` drawn from the initial belief and
moves ``(s, q) -> (s', delta(q, L(s')))``. A product state ``(s, q)`` has the flat index
``s * num_dra_states + q``. Rabin pair ``(fin, inf)`` gives ``Repeat = S x inf`` and
``Avoid = S x fin``: a run is accepted when, for some pair, it visits Repeat infinitely often
and Avoid finitely often (the sets of seed 000, section 6).

Example
-------
>>> import numpy as np
>>> from solver.ltl.translate import translate
>>> dra = translate("F b & G !c")
>>> P = np.array([[0.0, 0.5, 0.5], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
>>> labels = {"b": np.array([False, True, False]), "c": np.array([False, False, True])}
>>> round(chain_probability(P, labels, 0, dra), 6)
0.5
"""

from __future__ import annotations

import difflib
from collections.abc import Mapping
from dataclasses import dataclass

import networkx as nx
import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from compiler.errors import Location
from compiler.ir.model import Model
from solver.ltl.automaton import RabinAutomaton, accepting
from solver.ltl.parser import LtlError


def label_letters(labels: Mapping[str, np.ndarray], dra: RabinAutomaton) -> np.ndarray:
    """The letter (bit mask over ``dra.propositions``) of every model state.

    Parameters
    ----------
    labels : mapping str -> bool array
        ``Model.labels``: which states carry each proposition.
    dra : RabinAutomaton

    Returns
    -------
    numpy.ndarray of int64, one letter per state

    Raises
    ------
    LtlError
        A proposition of the formula that no label names (with the nearest name).
    """
    if not labels and dra.propositions:
        raise LtlError(f"the model has no labels for {dra.propositions[0]!r}", Location("ltl"))
    size = len(next(iter(labels.values()))) if labels else 1
    letters = np.zeros(size, dtype=np.int64)
    for bit, name in enumerate(dra.propositions):
        if name not in labels:
            close = difflib.get_close_matches(name, list(labels), n=1)
            hint = f"did you mean {close[0]!r}?" if close else f"labels: {', '.join(labels)}"
            raise LtlError(f"unknown proposition {name!r}", Location("ltl"), hint)
        letters |= np.asarray(labels[name], dtype=bool).astype(np.int64) << bit
    return letters


def model_letters(model: Model, dra: RabinAutomaton) -> np.ndarray:
    """:func:`label_letters` of ``model.labels``."""
    return label_letters(model.labels, dra)


@dataclass(frozen=True)
class ProductSpace:
    """The states ``S x Q`` of a model with a DRA and what the synthesis needs of them.

    Attributes
    ----------
    num_model_states, num_dra_states : int
    delta : numpy.ndarray
        ``delta[q, s2]``: the DRA state after the model enters ``s2`` from DRA state ``q``.
    initial_dra_state : numpy.ndarray
        ``initial_dra_state[s]`` = ``delta(q0, L(s))``.
    repeat, avoid : tuple of bool arrays over the flat product index, one per pair
    """

    num_model_states: int
    num_dra_states: int
    delta: np.ndarray
    initial_dra_state: np.ndarray
    repeat: tuple[np.ndarray, ...]
    avoid: tuple[np.ndarray, ...]

    @property
    def size(self) -> int:
        """``|S| * |Q|``."""
        return self.num_model_states * self.num_dra_states

    def index(self, s: int, q: int) -> int:
        """The flat index of ``(s, q)``."""
        return s * self.num_dra_states + q

    def initial_distribution(self, b0: np.ndarray) -> np.ndarray:
        """The product's initial distribution from a model belief ``b0``."""
        dist = np.zeros(self.size)
        s = np.arange(self.num_model_states)
        np.add.at(dist, s * self.num_dra_states + self.initial_dra_state, b0)
        return dist


def product_space(letters: np.ndarray, dra: RabinAutomaton) -> ProductSpace:
    """Build the :class:`ProductSpace` from each model state's letter.

    Example
    -------
    >>> from solver.ltl.translate import translate
    >>> space = product_space(np.array([0, 1]), translate("F a"))
    >>> space.size, [int(r.sum()) for r in space.repeat]
    (4, [2])
    """
    table = np.asarray(dra.transitions, dtype=np.int64)
    delta = table[:, letters]
    n_s, n_q = len(letters), dra.num_states
    repeat, avoid = [], []
    for pair in dra.pairs:
        inf = np.zeros(n_q, dtype=bool)
        fin = np.zeros(n_q, dtype=bool)
        inf[list(pair.inf)] = True
        fin[list(pair.fin)] = True
        repeat.append(np.tile(inf, n_s))
        avoid.append(np.tile(fin, n_s))
    return ProductSpace(n_s, n_q, delta, table[dra.initial, letters], tuple(repeat), tuple(avoid))


def chain_probability(
    P: np.ndarray | sp.spmatrix,
    labels: Mapping[str, np.ndarray],
    initial: int,
    dra: RabinAutomaton,
) -> float:
    """The probability that a labelled Markov chain's path from ``initial`` satisfies the DRA.

    The reachable product is built, its bottom SCCs found (networkx); a bottom SCC is
    accepting when some pair's ``inf`` meets it and its ``fin`` does not. The probability
    of reaching the accepting ones is one sparse linear solve (scipy).

    Parameters
    ----------
    P : (n, n) array or sparse matrix
        Row-stochastic transition matrix.
    labels : mapping str -> bool array
        The propositions of each state.
    initial : int
        The start state.
    dra : RabinAutomaton

    Returns
    -------
    float
    """
    matrix = sp.csr_matrix(P)
    letters = label_letters(labels, dra)
    start = (initial, dra.transitions[dra.initial][letters[initial]])
    index = {start: 0}
    order = [start]
    rows, cols, vals = [], [], []
    for i, (s, q) in enumerate(order):
        lo, hi = matrix.indptr[s], matrix.indptr[s + 1]
        for s2, p in zip(matrix.indices[lo:hi], matrix.data[lo:hi], strict=True):
            key = (int(s2), dra.transitions[q][letters[s2]])
            if key not in index:
                index[key] = len(order)
                order.append(key)
            rows.append(i)
            cols.append(index[key])
            vals.append(p)
    n = len(order)
    graph = nx.DiGraph()
    graph.add_nodes_from(range(n))
    graph.add_edges_from(zip(rows, cols, strict=True))
    good = np.zeros(n, dtype=bool)
    condensed = nx.condensation(graph)
    for c in condensed.nodes:
        if condensed.out_degree(c) == 0:
            members = condensed.nodes[c]["members"]
            if accepting({order[i][1] for i in members}, dra.pairs):
                good[list(members)] = True
    if not good.any():
        return 0.0
    reaches = set(np.flatnonzero(good).tolist())
    frontier = list(reaches)
    while frontier:
        for source in graph.predecessors(frontier.pop()):
            if source not in reaches:
                reaches.add(source)
                frontier.append(source)
    unknown = np.array([i not in reaches or good[i] for i in range(n)])
    solve = np.flatnonzero(~unknown)
    x = good.astype(float)
    if solve.size:
        Q = sp.csr_matrix((vals, (rows, cols)), shape=(n, n))
        A = sp.identity(solve.size, format="csr") - Q[solve][:, solve]
        b = np.asarray(Q[solve][:, np.flatnonzero(good)].sum(axis=1)).ravel()
        x[solve] = spla.spsolve(A.tocsc(), b)
    return float(x[0])
