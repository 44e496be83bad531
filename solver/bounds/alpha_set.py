"""The lower bound: a growing set Gamma of alpha vectors, stored ``|S| x K`` (solvers.md §4).

Storage is row-major over states so that the rows of a belief's support come out as one
contiguous gather (``Gamma[supp] -> (|supp|, K)``), which is what every best-alpha search needs.
Queries scan only the vectors from a given position on, so callers can cache their best value
and scan only newer vectors; pruning bumps :attr:`AlphaSet.epoch` so such caches know to
start over.

Examples
--------
>>> import numpy as np
>>> gamma = AlphaSet(2)
>>> gamma.add(np.array([1.0, 0.0]), 0), gamma.add(np.array([0.0, 1.0]), 1)
(0, 1)
>>> value, best = gamma.best(np.array([0, 1]), np.array([[0.3], [0.7]]))
>>> value.tolist(), best.tolist()
([0.7], [1])
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from solver.growing import GrowingArray, GrowingMatrix
from solver.kernels.solver_model import SolverModel

#: Tolerance of pointwise dominance (as in SARSOP).
DOMINANCE_TOLERANCE = 1e-10


class AlphaSet:
    """Alpha vectors with their actions.

    Parameters
    ----------
    num_states : int
    """

    def __init__(self, num_states: int):
        self.vectors_t = GrowingMatrix(num_states)
        self.actions = GrowingArray(np.int64)
        self.epoch = 0
        self.entries_scanned = 0

    @classmethod
    def of_vectors(cls, vectors: np.ndarray) -> AlphaSet:
        """A set holding the rows of ``vectors`` (shape ``(|A|, |S|)``), row ``a`` for action ``a``.

        Examples
        --------
        >>> gamma = AlphaSet.of_vectors(np.array([[1.0, 0.0], [0.0, 1.0]]))
        >>> len(gamma), gamma.actions.view().tolist()
        (2, [0, 1])
        """
        gamma = cls(vectors.shape[1])
        for action, alpha in enumerate(vectors):
            gamma.add(alpha, action)
        return gamma

    def __len__(self) -> int:
        return len(self.actions)

    def add(self, alpha: np.ndarray, action: int, support: np.ndarray | None = None) -> int:
        """Append ``alpha`` (shape ``(|S|,)``) for ``action``; returns its position.

        ``support`` (the belief the vector was built at) is not needed here; the MOMDP set
        (:class:`~solver.bounds.momdp_alpha_set.MomdpAlphaSet`) files the vector by it.
        """
        self.vectors_t.append(alpha)
        self.actions.append(action)
        return len(self.actions) - 1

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
        """The backed-up vector of ``action`` at a belief on ``support``, in this set's form.

        ``child_best[k]`` is the position of the vector best at the child ``(child_actions[k],
        child_observations[k])``; observations without a child use ``fallback`` (see
        :meth:`~solver.kernels.solver_model.SolverModel.backup_from_children`), the vector best
        at the belief ``(support, vals)``. Here the vector covers every state; ``support``
        and ``vals`` matter to the MOMDP set only.
        """
        return sm.backup_from_children(
            action, self.vectors_t.view(), child_actions, child_observations, child_best, fallback
        )

    def value_at(self, alpha: np.ndarray, support: np.ndarray, vals: np.ndarray) -> float:
        """``alpha . b`` of a vector from :meth:`backup` at the belief ``(support, vals)``."""
        return float(alpha[support] @ vals)

    def best_rows(
        self, beliefs: sp.csr_matrix, states: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """Best value and position over all vectors for each row of ``beliefs``.

        ``beliefs`` has one column per entry of ``states`` (the rows' union of supports).
        """
        scores = np.asarray(beliefs @ self.vectors_t.rows(states))
        best = np.argmax(scores, axis=1)
        return scores[np.arange(scores.shape[0]), best], best

    def lowest(self) -> float:
        """The smallest entry of any vector (a floor of the lower bound)."""
        return float(self.vectors_t.view().min())

    def policy_fields(self) -> dict[str, np.ndarray]:
        """The :class:`~solver.policy.alpha.AlphaVectorPolicy` keywords of the set.

        The vectors are shared with the set, not copied (:meth:`policy_arrays`).
        """
        vectors, actions = self.policy_arrays(share=True)
        return {"vectors": vectors, "actions": actions}

    def vectors(self) -> np.ndarray:
        """``(K, |S|)`` copy of the vectors."""
        return self.vectors_t.view()[:, : len(self)].T.copy()

    def policy_arrays(self, *, share: bool = False) -> tuple[np.ndarray, np.ndarray]:
        """``(vectors, actions)``, consistent even after an interrupted :meth:`add`.

        With ``share`` the vectors are a ``(K, |S|)`` view of the set's own buffer, not a
        copy (:meth:`~solver.growing.GrowingMatrix.shared_view`: pruning later moves the set
        to a new buffer, so the view keeps its values); else a C-ordered copy.

        Examples
        --------
        >>> gamma = AlphaSet.of_vectors(np.array([[1.0, 0.0], [0.0, 1.0]]))
        >>> vectors, actions = gamma.policy_arrays(share=True)
        >>> _ = gamma.keep(np.array([False, True]))
        >>> vectors.tolist(), actions.tolist(), gamma.vectors().tolist()
        ([[1.0, 0.0], [0.0, 1.0]], [0, 1], [[0.0, 1.0]])
        """
        count = min(len(self.vectors_t), len(self.actions))
        actions = self.actions.view()[:count].copy()
        if share:
            return self.vectors_t.shared_view()[:, :count].T, actions
        return self.vectors_t.view()[:, :count].T.copy(), actions

    def best(
        self, support: np.ndarray, columns: np.ndarray, start: int = 0
    ) -> tuple[np.ndarray, np.ndarray]:
        """Best value and position over vectors ``start:`` for each column over ``support``.

        Returns ``(-inf, -1)`` for every column when there are no such vectors.
        """
        count = len(self.actions)
        if start >= count:
            m = columns.shape[1]
            return np.full(m, -np.inf), np.full(m, -1, dtype=np.int64)
        block = self.vectors_t.rows(support, start)[:, : count - start]
        self.entries_scanned += block.size
        scores = columns.T @ block  # (m, K')
        best = np.argmax(scores, axis=1)
        return scores[np.arange(scores.shape[0]), best], best + start

    def newest(self, states: np.ndarray) -> np.ndarray:
        """Position of the newest vector that can score a belief holding each of ``states``.

        A node refreshed when the set had ``n`` vectors needs no new refresh while this is
        below ``n``. Every flat vector scores every belief: ``len(self) - 1`` for each.
        """
        return np.full(np.size(states), len(self.actions) - 1, dtype=np.int64)

    def values(self, support: np.ndarray, vals: np.ndarray) -> np.ndarray:
        """``alpha . b`` for every vector at the sparse belief ``(support, vals)``."""
        return vals @ self.vectors_t.rows(support)

    # -- pruning --------------------------------------------------------------------
    def keep(self, mask: np.ndarray) -> int:
        """Keep only the vectors where ``mask`` holds; returns how many were dropped."""
        mask = np.asarray(mask, dtype=bool)
        dropped = int((~mask).sum())
        if dropped:
            self.vectors_t.keep(mask)  # in place: no copy of the kept vectors
            self.actions.replace(self.actions.view()[mask])
            self.epoch += 1
        return dropped

    def dominated(self, first_new: int) -> np.ndarray:
        """Mask of vectors pointwise dominated by another one, comparing ``first_new:`` with all.

        Only pairs involving a vector at position ``>= first_new`` are compared (the older
        ones were compared with each other last time), so the cost is ``O(new * K * |S|)``.
        Of two equal vectors the older one is kept.
        """
        gamma_t = self.vectors_t.view()
        count = gamma_t.shape[1]
        out = np.zeros(count, dtype=bool)
        for j in range(first_new, count):
            column = gamma_t[:, j : j + 1]
            others = np.arange(count) != j
            covers = (gamma_t >= column - DOMINANCE_TOLERANCE).all(axis=0) & others
            covers &= ~out
            if covers.any():
                out[j] = True
                continue
            # no live vector covers j, so none equals it: whatever j covers is strictly worse
            out |= (column >= gamma_t - DOMINANCE_TOLERANCE).all(axis=0) & others
        return out
