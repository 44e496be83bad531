"""The lower bound of a MOMDP: alpha vectors kept per value of the fully observed variables.

When a model's observed state variables (``Variable.observed``) are revealed by every
observation (:func:`compiler.ir.check.unrevealed_observed`), and so seen at the start too (the
search then has a root per value the initial belief gives mass to), every belief the search
meets lies on one *slice* ``{s : x(s) = x}`` of the state space, ``x``
the joint value of the observed variables (:class:`~solver.policy.momdp.MomdpLayout`). A
vector is then needed on its slice only: SARSOP's MOMDP representation (Ong et al., 2010)
stores ``|Y|`` entries per vector instead of ``|X||Y|``, scans only the vectors of the
belief's slice, and backs a vector up over the ``|Y|`` states of the slice, not all ``|S|``.

:class:`MomdpAlphaSet` is that set, with the interface the search engine uses
(:class:`~solver.bounds.alpha_set.AlphaSet`'s): positions are global and in the order of
addition, so the engine's "vectors added since" stamps work unchanged. Each slice starts with
the blind policies' vectors, and pruning always leaves a slice at least one vector, so every
belief has a finite lower bound. :func:`alpha_set_for` picks the set for a model.

Soundness: a vector of slice ``x`` is the value, on that slice, of the conditional plan its
backup built; outside the slice the plan is worth at least ``min R / (1 - discount)``, which is
what the negligible transitions left out of the predictions are charged.

Examples
--------
>>> import numpy as np
>>> from solver.policy.momdp import MomdpLayout
>>> layout = MomdpLayout(x=np.array([0, 0, 1, 1]), y=np.array([0, 1, 0, 1]), num_x=2, num_y=2)
>>> gamma = MomdpAlphaSet(layout, floor=-10.0)
>>> gamma.add(np.array([1.0, 0.0]), 0, np.array([0]))  # on slice 0 (state 0)
0
>>> gamma.add(np.array([5.0, 5.0]), 1, np.array([3]))  # on slice 1 (state 3)
1
>>> value, best = gamma.best(np.array([0, 1]), np.array([[0.3], [0.7]]))
>>> value.tolist(), best.tolist()  # the slice-1 vector does not count on slice 0
([0.3], [0])
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from compiler.ir.check import unrevealed_observed
from compiler.ir.model import Model
from solver.bounds.alpha_set import AlphaSet
from solver.growing import GrowingArray, GrowingMatrix
from solver.kernels.solver_model import SolverModel
from solver.policy.momdp import MomdpLayout

#: Columns a slice's storage starts with (it doubles when full).
SLICE_CAPACITY = 8


@dataclass
class _SliceStep:
    """What a backup of one action on one slice needs, gathered once and cached.

    ``transitions`` maps the slice's states (rows, by hidden index) to ``successors`` (flat
    states, columns); ``obs_*`` are the observation entries of those successors.
    """

    transitions: sp.csr_matrix
    successors: np.ndarray
    obs_rows: np.ndarray
    obs_columns: np.ndarray
    obs_probabilities: np.ndarray
    rewards: np.ndarray
    lost: np.ndarray | None


class MomdpAlphaSet:
    """Alpha vectors of a MOMDP, each over the hidden states of one observed value.

    Parameters
    ----------
    layout : MomdpLayout
        Observed index ``x`` and hidden index ``y`` of every flat state.
    floor : float
        A lower bound on any plan's value at any state (``min R / (1 - discount)``).
    """

    def __init__(self, layout: MomdpLayout, floor: float):
        self.state_x = np.asarray(layout.x, dtype=np.int64)
        self.state_y = np.asarray(layout.y, dtype=np.int64)
        self.num_x, self.num_y = int(layout.num_x), int(layout.num_y)
        self.layout = layout
        self.states_of = np.empty((self.num_x, self.num_y), dtype=np.int64)
        self.states_of[self.state_x, self.state_y] = np.arange(self.state_x.size)
        self.floor = float(floor)
        self._vectors: list[GrowingMatrix | None] = [None] * self.num_x
        self._ids: list[GrowingArray | None] = [None] * self.num_x
        self._oldest = np.full(self.num_x, -1, dtype=np.int64)  # each slice's first vector
        self._newest = np.full(self.num_x, -1, dtype=np.int64)  # and its last
        self.actions = GrowingArray(np.int64)
        self.vector_x = GrowingArray(np.int64)
        self.vector_column = GrowingArray(np.int64)
        self._steps: dict[tuple[int, int], _SliceStep] = {}
        self.epoch = 0
        self.entries_scanned = 0

    @classmethod
    def of_vectors(cls, layout: MomdpLayout, vectors: np.ndarray, floor: float) -> MomdpAlphaSet:
        """A set holding every row of ``vectors`` (``(|A|, |S|)``, row ``a`` for action ``a``)
        on every slice.

        Examples
        --------
        >>> layout = MomdpLayout(np.array([0, 1]), np.array([0, 0]), 2, 1)
        >>> gamma = MomdpAlphaSet.of_vectors(layout, np.array([[1.0, 2.0]]), floor=0.0)
        >>> len(gamma), gamma.vector_x.view().tolist()
        (2, [0, 1])
        """
        gamma = cls(layout, floor)
        for x in range(gamma.num_x):
            for action, alpha in enumerate(vectors):
                gamma._append(alpha[gamma.states_of[x]], action, x)
        return gamma

    def __len__(self) -> int:
        return len(self.actions)

    def slice_of(self, support: np.ndarray) -> int:
        """The observed index of a belief on ``support`` (one slice)."""
        return int(self.state_x[support[0]])

    def _append(self, alpha: np.ndarray, action: int, x: int) -> int:
        if self._vectors[x] is None:
            self._vectors[x] = GrowingMatrix(self.num_y, SLICE_CAPACITY)
            self._ids[x] = GrowingArray(np.int64)
        position = len(self.actions)
        if not len(self._ids[x]):
            self._oldest[x] = position
        self._newest[x] = position
        self.vector_column.append(len(self._vectors[x]))
        self._vectors[x].append(alpha)
        self._ids[x].append(position)
        self.actions.append(action)
        self.vector_x.append(x)
        return position

    def add(self, alpha: np.ndarray, action: int, support: np.ndarray | None = None) -> int:
        """Append ``alpha`` (shape ``(|Y|,)``) for ``action`` on the slice of ``support``."""
        if support is None:
            raise ValueError("a MOMDP vector needs the support of the belief it was built at")
        return self._append(alpha, action, self.slice_of(support))

    # -- queries ----------------------------------------------------------------------
    def _scores(
        self, x: int, rows_y: np.ndarray, columns: np.ndarray, start: int
    ) -> tuple[np.ndarray, np.ndarray] | None:
        """Best value and global position over slice ``x``'s vectors from ``start`` on."""
        ids = self._ids[x]
        if ids is None:
            return None
        ids = ids.view()
        first = int(np.searchsorted(ids, start))
        if first >= ids.size:
            return None
        block = self._vectors[x].rows(rows_y, first)
        self.entries_scanned += block.size
        scores = columns.T @ block
        best = np.argmax(scores, axis=1)
        return scores[np.arange(scores.shape[0]), best], ids[first + best]

    def best(
        self, support: np.ndarray, columns: np.ndarray, start: int = 0
    ) -> tuple[np.ndarray, np.ndarray]:
        """Best value and position over vectors ``start:`` for each column over ``support``.

        Each column (a belief, possibly unnormalised) lies on one slice; the columns may lie
        on different ones. ``(-inf, -1)`` where the column's slice has no such vector.
        """
        m = columns.shape[1]
        value, position = np.full(m, -np.inf), np.full(m, -1, dtype=np.int64)
        if start >= len(self.actions) or m == 0:
            return value, position
        xs = self.state_x[support]
        if xs[0] == xs[-1] and (xs == xs[0]).all():
            x = int(xs[0])
            if self._newest[x] >= start:
                found = self._scores(x, self.state_y[support], columns, start)
                if found is not None:
                    value[:], position[:] = found
            return value, position
        # the children of a belief lie on a few slices: order rows and columns by slice,
        # then each slice is one block of the reordered matrix (views, no fancy indexing)
        column_x = xs[np.argmax(columns > 0, axis=0)]
        row_order = np.argsort(xs, kind="stable")
        col_order = np.argsort(column_x, kind="stable")
        xs, column_x = xs[row_order], column_x[col_order]
        hidden = self.state_y[support[row_order]]
        block = columns[row_order][:, col_order]
        slices = np.unique(column_x)
        row_cuts = np.searchsorted(xs, slices).tolist() + [xs.size]
        col_cuts = np.searchsorted(column_x, slices).tolist() + [m]
        row_ends = np.searchsorted(xs, slices, side="right").tolist()
        for k, x in enumerate(slices.tolist()):
            if self._newest[x] < start:
                continue
            lo, hi = row_cuts[k], row_ends[k]
            c_lo, c_hi = col_cuts[k], col_cuts[k + 1]
            found = self._scores(x, hidden[lo:hi], block[lo:hi, c_lo:c_hi], start)
            if found is not None:
                cols = col_order[c_lo:c_hi]
                value[cols], position[cols] = found
        return value, position

    def best_rows(
        self, beliefs: sp.csr_matrix, states: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """Best value and position over all vectors for each row of ``beliefs``.

        ``beliefs`` has one column per entry of ``states``; each row lies on one slice.
        """
        n = beliefs.shape[0]
        value, position = np.full(n, -np.inf), np.full(n, -1, dtype=np.int64)
        xs = self.state_x[states]
        row_x = xs[beliefs.indices[beliefs.indptr[:-1]]]
        for x in np.unique(row_x):
            rows, cols = np.flatnonzero(row_x == x), np.flatnonzero(xs == x)
            block = beliefs[rows][:, cols]
            found = self._scores(int(x), self.state_y[states[cols]], block.T.toarray(), 0)
            if found is not None:
                value[rows], position[rows] = found
        return value, position

    def newest(self, states: np.ndarray) -> np.ndarray:
        """Position of the newest vector on the slice of each of ``states`` (-1: none).

        A node refreshed when the set had ``n`` vectors needs no new refresh while its
        slice's newest is below ``n``: vectors added to other slices cannot score it.
        """
        return self._newest[self.state_x[states]]

    def value_at(self, alpha: np.ndarray, support: np.ndarray, vals: np.ndarray) -> float:
        """``alpha . b`` of a vector from :meth:`backup` at the belief ``(support, vals)``."""
        return float(alpha[self.state_y[support]] @ vals)

    def lowest(self) -> float:
        """The smallest entry of any vector (a floor of the lower bound)."""
        return min(float(m.view().min()) for m in self._vectors if m is not None and len(m))

    # -- backup -----------------------------------------------------------------------
    def _step(self, sm: SolverModel, x: int, action: int) -> _SliceStep:
        key = (x, action)
        step = self._steps.get(key)
        if step is None:
            rows = self.states_of[x]
            block = sm.T_kept[action][rows]
            successors, column = np.unique(block.indices, return_inverse=True)
            transitions = sp.csr_matrix(
                (block.data, column.ravel(), block.indptr), shape=(rows.size, successors.size)
            )
            emitted = sm.O[action][successors].tocoo()
            step = _SliceStep(
                transitions,
                successors,
                emitted.row.astype(np.int64),
                emitted.col.astype(np.int64),
                emitted.data,
                sm.R[rows, action].copy(),
                None if sm.lost is None else sm.lost[rows, action].copy(),
            )
            self._steps[key] = step
        return step

    def backup(
        self,
        sm: SolverModel,
        action: int,
        child_actions: np.ndarray,
        child_observations: np.ndarray,
        child_best: np.ndarray,
        fallback: int,
        support: np.ndarray,
        vals: np.ndarray,
    ) -> np.ndarray:
        """The backed-up vector of ``action`` on the slice of ``support`` (shape ``(|Y|,)``).

        ``alpha(y) = R(s,a) + discount sum_s' T_a(s,s') sum_o O_a(s',o) alpha_o(y(s'))`` for the
        slice's states ``s``, ``alpha_o`` the vector best at the child of observation ``o``
        (``child_best``). An observation without a child (one the belief ``(support, vals)``
        cannot see, but other states of the slice can) takes, as SARSOP's
        ``BackupAlphaPlaneMOMDP`` does, the vector of the successor's slice best at the
        belief's own hidden part: a plan that is good around the belief, where the slice's
        oldest (blind) vector would make the new vector useless away from its support.
        ``fallback`` is the flat set's rule (:class:`~solver.bounds.alpha_set.AlphaSet`) and
        not used here.
        """
        x = self.slice_of(support)
        step = self._step(sm, x, action)
        chosen = np.full(sm.num_observations, -1, dtype=np.int64)
        mine = child_actions == action
        chosen[child_observations[mine]] = child_best[mine]
        vector = chosen[step.obs_columns]
        missing = np.flatnonzero(vector < 0)
        if missing.size:
            target = self.state_x[step.successors[step.obs_rows[missing]]]
            hidden = self.state_y[support]
            for t in np.unique(target).tolist():
                found = self._scores(t, hidden, vals[:, None], 0)
                vector[missing[target == t]] = self._oldest[t] if found is None else found[1][0]
        values = np.empty(vector.size)
        hidden = self.state_y[step.successors[step.obs_rows]]
        for k in np.unique(vector):
            entries = np.flatnonzero(vector == k)
            storage = self._vectors[int(self.vector_x.raw[k])]
            values[entries] = storage.view()[hidden[entries], int(self.vector_column.raw[k])]
        onward_values = np.bincount(
            step.obs_rows, step.obs_probabilities * values, minlength=step.successors.size
        )
        onward = step.transitions @ onward_values
        if step.lost is not None:  # left-out transitions lead somewhere worth >= the floor
            onward += step.lost * self.floor
        return step.rewards + sm.discount * onward

    # -- pruning and output -------------------------------------------------------------
    def keep(self, mask: np.ndarray) -> int:
        """Keep the vectors where ``mask`` holds; a slice left with none keeps its oldest."""
        mask = np.array(mask, dtype=bool)
        for ids in self._ids:
            if ids is not None and len(ids) and not mask[ids.view()].any():
                mask[ids.view()[0]] = True  # a slice is never left without a bound
        dropped = int((~mask).sum())
        if not dropped:
            return 0
        renumbered = np.cumsum(mask) - 1
        column = np.empty(mask.size, dtype=np.int64)
        for x, ids in enumerate(self._ids):
            if ids is None:
                continue
            kept = mask[ids.view()]
            self._vectors[x].keep(kept)
            survivors = ids.view()[kept]
            column[survivors] = np.arange(survivors.size)
            ids.replace(renumbered[survivors])
            self._oldest[x] = renumbered[survivors[0]]
            self._newest[x] = renumbered[survivors[-1]]
        self.vector_column.replace(column[mask])
        self.actions.replace(self.actions.view()[mask])
        self.vector_x.replace(self.vector_x.view()[mask])
        self.epoch += 1
        return dropped

    def policy_fields(self) -> dict[str, object]:
        """The :class:`~solver.policy.alpha.AlphaVectorPolicy` keywords of the set: vectors
        ``(K, |Y|)``, their actions, their observed index and the layout."""
        count = min(len(self.actions), len(self.vector_x), len(self.vector_column))
        vectors = np.empty((count, self.num_y))
        for x, ids in enumerate(self._ids):
            if ids is not None:
                live = ids.view() < count
                vectors[ids.view()[live]] = self._vectors[x].view()[:, live].T
        return {
            "vectors": vectors,
            "actions": self.actions.view()[:count].copy(),
            "vector_x": self.vector_x.view()[:count].copy(),
            "layout": self.layout,
        }


#: With ``momdp=None`` the vectors are split per observed value only on models of at least
#: this many states. A flat vector built on one slice is the value of its plan on every
#: other slice too, and the search uses those values; a split vector drops them, but costs
#: ``|X|`` times less to back up and score. Measured (s to 1% of SARSOP's 60 s bound, root
#: backups after each trial): the waiter with its navigation observed (200 states, 8 values)
#: 1.15-1.20 flat, 1.69-2.02 split; TagAvoid.pomdpx (870 states, 29 robot cells) 9.5 s flat,
#: 7.6 s split; RockSample_7_8.pomdpx (12,800 states) after 20 s 21.40 split against 21.24
#: flat, its alpha set 19 MB against 328 MB; RockSample_11_11.pomdpx (249,856 states, 2 MB
#: per flat vector) needs the split.
MOMDP_FROM_STATES = 512


def observed_split(model: Model) -> MomdpLayout | None:
    """The split by the observed variables, when the model keeps their promise (else None).

    Observed variables revealed by every observation are seen after every step, and at the
    start too: the search then gives every value of them at ``b0`` a root of its own
    (:class:`~solver.search.engine.BoundSearch`), and may keep its vectors per value.

    Examples
    --------
    >>> from compiler.ir.examples import tiger
    >>> observed_split(tiger()) is None
    True
    """
    layout = MomdpLayout.of(model)
    return layout if momdp_refusal(model, layout) is None else None


def momdp_refusal(model: Model, layout: MomdpLayout) -> str | None:
    """Why the MOMDP set cannot serve ``model`` (None when it can).

    Examples
    --------
    >>> from compiler.ir.examples import tiger
    >>> momdp_refusal(tiger(), MomdpLayout.of(tiger()))
    'no state variable is marked observed'
    """
    if layout.is_flat:
        return "no state variable is marked observed"
    if not model.discount < 1.0:
        return "the discount is 1 (no finite floor for the plans' values)"
    if unrevealed_observed(model) is not None:
        return "an observed variable is not revealed by every observation"
    return None


def alpha_set_for(
    model: Model, sm: SolverModel, blind: np.ndarray, momdp: bool | None = None
) -> AlphaSet | MomdpAlphaSet:
    """The lower bound's set for ``model``, started from the blind vectors ``blind``.

    Parameters
    ----------
    model : Model
    sm : SolverModel
    blind : numpy.ndarray, shape (|A|, |S|)
    momdp : bool or None
        None: the MOMDP set when :func:`momdp_refusal` finds no reason against it and the
        model has at least :data:`MOMDP_FROM_STATES` states; False: the flat set; True: the
        MOMDP set, or ValueError with the reason.

    Returns
    -------
    AlphaSet or MomdpAlphaSet

    Examples
    --------
    >>> from compiler.ir.examples import tiger
    >>> from solver.bounds.initial import blind_lower_bound
    >>> sm = SolverModel(tiger())
    >>> type(alpha_set_for(tiger(), sm, blind_lower_bound(sm))).__name__
    'AlphaSet'
    """
    if momdp is False or (momdp is None and model.num_states < MOMDP_FROM_STATES):
        return AlphaSet.of_vectors(blind)
    layout = MomdpLayout.of(model)
    refusal = momdp_refusal(model, layout)
    if refusal is not None:
        if momdp:
            raise ValueError(f"cannot solve as a MOMDP: {refusal}")
        return AlphaSet.of_vectors(blind)
    floor = float(sm.R.min()) / (1.0 - sm.discount)
    return MomdpAlphaSet.of_vectors(layout, blind, floor)
