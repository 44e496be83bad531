"""The ``Policy`` interface every solver returns and the runtime reads.

A policy maps a belief (a probability vector over the model's flat states) to an action
index and estimates the value of that belief:

- :class:`Policy` is the protocol: ``action(belief) -> int`` and ``value(belief) -> float``.
- :class:`AlphaVectorPolicy` is a set of alpha vectors with their actions (PBVI, Perseus,
  HSVI, SARSOP). ``value(b) = max_k alpha_k . b`` is a lower bound on the optimal value when a
  solver produced it; ``action(b)`` is the action of the maximising vector.
- :class:`BoundsHistory` records ``(seconds, lower, upper)`` at the initial belief over a run.

Finite-state controllers (bounded policy iteration) will implement the same protocol over
controller nodes.

Examples
--------
>>> import numpy as np
>>> policy = AlphaVectorPolicy(np.array([[1.0, 0.0], [0.0, 1.0]]), np.array([0, 1]))
>>> policy.action(np.array([0.2, 0.8])), policy.value(np.array([0.2, 0.8]))
(1, 0.8)
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol, runtime_checkable

import numpy as np
import scipy.sparse as sp

from compiler.atomic import atomic_path
from compiler.errors import Location, ModelFileError
from solver.policy.momdp import MomdpLayout


@runtime_checkable
class Policy(Protocol):
    """What the runtime and the simulator need from a policy."""

    def action(self, belief: np.ndarray) -> int:
        """Index of the action to take at ``belief``."""
        ...

    def value(self, belief: np.ndarray) -> float:
        """Estimated (for solver output: lower-bound) value of ``belief``."""
        ...


@dataclass
class BoundsHistory:
    """Bounds at the initial belief over a solver run (for anytime plots and tests)."""

    seconds: list[float] = field(default_factory=list)
    lower: list[float] = field(default_factory=list)
    upper: list[float] = field(default_factory=list)

    def record(self, seconds: float, lower: float, upper: float) -> None:
        """Append one point."""
        self.seconds.append(float(seconds))
        self.lower.append(float(lower))
        self.upper.append(float(upper))

    def __len__(self) -> int:
        return len(self.seconds)

    def as_array(self) -> np.ndarray:
        """``(n, 3)`` array of ``(seconds, lower, upper)``."""
        return np.column_stack([self.seconds, self.lower, self.upper]).reshape(-1, 3)


@dataclass
class AlphaVectorPolicy:
    """A piecewise-linear value function: alpha vectors and the action of each.

    Parameters
    ----------
    vectors : numpy.ndarray, shape (K, |S|)
        The alpha vectors over flat states.
    actions : numpy.ndarray of int, shape (K,)
        ``actions[k]`` is the action whose backup produced ``vectors[k]``.
    lower, upper : float
        Bounds on the optimal value at the model's initial belief when the solver stopped
        (``upper`` is ``inf`` for solvers without an upper bound).
    history : BoundsHistory
        The bounds over the run.
    method : str
        Name of the solver that built it.
    info : dict
        JSON-ready solver statistics (iterations, backups, ...).
    vector_x, layout : numpy.ndarray of int and MomdpLayout, optional
        A MOMDP policy (SARSOP's split by the fully observed variables, as the search
        builds it for such models): ``vectors`` has shape ``(K, num_y)``, vector ``k`` holds
        the values of the states whose observed index ``layout.x`` is ``vector_x[k]``,
        ordered by their hidden index ``layout.y``. A belief on one observed value is scored
        by that value's vectors only; one spread over several is worth the sum of its parts'
        values and takes the action of its heaviest part.
    """

    vectors: np.ndarray
    actions: np.ndarray
    lower: float = float("-inf")
    upper: float = float("inf")
    history: BoundsHistory = field(default_factory=BoundsHistory)
    method: str = ""
    info: dict[str, Any] = field(default_factory=dict)
    vector_x: np.ndarray | None = None
    layout: MomdpLayout | None = None

    def __post_init__(self) -> None:
        self.vectors = np.atleast_2d(np.asarray(self.vectors, dtype=np.float64))
        self.actions = np.asarray(self.actions, dtype=np.int64).reshape(-1)
        if self.vectors.shape[0] != self.actions.shape[0]:
            raise ValueError(f"{self.vectors.shape[0]} vectors but {self.actions.shape[0]} actions")
        if (self.vector_x is None) != (self.layout is None):
            raise ValueError("a MOMDP policy needs both vector_x and layout")
        self._by_x: dict[int, np.ndarray] = {}
        if self.layout is not None:
            self.vector_x = np.asarray(self.vector_x, dtype=np.int64).reshape(-1)
            if self.vector_x.shape != self.actions.shape:
                raise ValueError(f"{self.vector_x.size} observed indices for {self.num_vectors}")
            if self.vectors.shape[1] != self.layout.num_y:
                raise ValueError(
                    f"MOMDP vectors have {self.vectors.shape[1]} entries, not {self.layout.num_y}"
                )
            order = np.argsort(self.vector_x, kind="stable")
            bounds = np.searchsorted(self.vector_x[order], np.arange(self.layout.num_x + 1))
            self._by_x = {x: order[bounds[x] : bounds[x + 1]] for x in range(self.layout.num_x)}

    @property
    def num_vectors(self) -> int:
        """Number of alpha vectors K."""
        return int(self.vectors.shape[0])

    @property
    def num_states(self) -> int:
        """Length of the beliefs the policy reads (the model's number of states)."""
        return int(self.vectors.shape[1] if self.layout is None else self.layout.x.size)

    def _part(self, x: int, support: np.ndarray, weights: np.ndarray) -> tuple[int, float]:
        """Best vector and ``alpha . b`` on observed value ``x`` (``support`` within it)."""
        candidates = self._by_x[x]
        if candidates.size == 0:
            raise ValueError(f"the policy has no vector for observed index {x}")
        scores = self.vectors[np.ix_(candidates, self.layout.y[support])] @ weights
        best = int(np.argmax(scores))
        return int(candidates[best]), float(scores[best])

    def _best(self, belief: np.ndarray) -> tuple[int, float]:
        """``(k, alpha_k . belief)`` of the best vector; over the belief's support when it is
        small (a runtime belief on a few of 10^4 states costs those states, not all)."""
        belief = np.asarray(belief, dtype=np.float64)
        support = np.flatnonzero(belief)
        if self.layout is not None:
            xs = self.layout.x[support]
            parts = [(x, xs == x) for x in np.unique(xs)]
            found = [self._part(int(x), support[m], belief[support[m]]) for x, m in parts]
            heaviest = int(np.argmax([belief[support[m]].sum() for _, m in parts]))
            return found[heaviest][0], float(sum(value for _, value in found))
        if support.size * 4 < belief.size:
            scores = self.vectors[:, support] @ belief[support]
        else:
            scores = self.vectors @ belief
        best = int(np.argmax(scores))
        return best, float(scores[best])

    def best_vector(self, belief: np.ndarray) -> int:
        """Index of the vector maximising ``alpha . belief``."""
        return self._best(belief)[0]

    def best_vectors(self, beliefs: np.ndarray | sp.spmatrix) -> np.ndarray:
        """:meth:`best_vector` of every row of ``beliefs`` (dense or sparse, ``(n, |S|)``).

        Examples
        --------
        >>> policy = AlphaVectorPolicy(np.array([[1.0, 0.0], [0.0, 1.0]]), np.array([0, 1]))
        >>> policy.best_vectors(np.array([[0.9, 0.1], [0.2, 0.8]])).tolist()
        [0, 1]
        """
        if self.layout is None:
            return np.argmax(np.asarray(beliefs @ self.vectors.T), axis=1)
        rows = sp.csr_matrix(beliefs)
        rows.eliminate_zeros()
        best = np.empty(rows.shape[0], dtype=np.int64)
        # rows on one observed value (all of them, in a simulation) are scored together
        xs = self.layout.x[rows.indices]
        starts = rows.indptr[:-1]
        filled = np.diff(rows.indptr) > 0
        low = np.full(rows.shape[0], -1)
        high = np.full(rows.shape[0], -2)
        low[filled] = np.minimum.reduceat(xs, starts[filled])
        high[filled] = np.maximum.reduceat(xs, starts[filled])
        for x in np.unique(low[low == high]):
            mine = np.flatnonzero((low == x) & (high == x))
            states = np.flatnonzero(self.layout.x == x)
            order = states[np.argsort(self.layout.y[states])]
            candidates = self._by_x[int(x)]
            if candidates.size == 0:
                raise ValueError(f"the policy has no vector for observed index {x}")
            scores = np.asarray(rows[mine][:, order] @ self.vectors[candidates].T)
            best[mine] = candidates[np.argmax(scores, axis=1)]
        for i in np.flatnonzero(low != high):  # spread over several values (or empty)
            best[i] = self.best_vector(rows[i].toarray().ravel())
        return best

    def flat_vectors(self, floor: float) -> np.ndarray:
        """The vectors over all ``|S|`` states, ``floor`` outside a MOMDP vector's own part.

        With ``floor`` a lower bound on any plan's value (``min R / (1 - discount)``) the
        flat vectors are lower bounds too; a flat policy's vectors are returned as they are.
        """
        if self.layout is None:
            return self.vectors
        flat = np.full((self.num_vectors, self.num_states), float(floor))
        for x, rows in self._by_x.items():
            states = np.flatnonzero(self.layout.x == x)
            flat[np.ix_(rows, states)] = self.vectors[np.ix_(rows, self.layout.y[states])]
        return flat

    def action(self, belief: np.ndarray) -> int:
        """Action of the best vector at ``belief``."""
        return int(self.actions[self.best_vector(belief)])

    def value(self, belief: np.ndarray) -> float:
        """``max_k alpha_k . belief`` (per observed part for a MOMDP policy)."""
        return self._best(belief)[1]

    # -- persistence -----------------------------------------------------------------
    def save(self, path: str | os.PathLike[str]) -> None:
        """Write the policy as ``.npz`` (bit-identical on :meth:`load`), atomically."""
        header = {
            "format": "pomdpc-policy",
            "version": 1,
            "kind": "alpha-vectors",
            "lower": self.lower,
            "upper": self.upper,
            "method": self.method,
            "info": self.info,
        }
        split = {}
        if self.layout is not None:
            header["momdp"] = {"num_x": self.layout.num_x, "num_y": self.layout.num_y}
            split = {"vector_x": self.vector_x, "state_x": self.layout.x, "state_y": self.layout.y}
        with atomic_path(path) as tmp, open(tmp, "wb") as handle:
            np.savez_compressed(
                handle,
                vectors=self.vectors,
                actions=self.actions,
                history=self.history.as_array(),
                header=np.frombuffer(json.dumps(header).encode(), dtype=np.uint8),
                **split,
            )

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> AlphaVectorPolicy:
        """Read a policy written by :meth:`save`."""
        try:
            data = np.load(Path(path), allow_pickle=False)
            header = json.loads(bytes(data["header"]).decode())
        except (OSError, ValueError, KeyError) as exc:
            raise ModelFileError(f"not a pomdpc policy file: {exc}", Location(str(path))) from None
        if header.get("format") != "pomdpc-policy":
            raise ModelFileError("not a pomdpc policy file", Location(str(path)))
        rows = data["history"]
        history = BoundsHistory(rows[:, 0].tolist(), rows[:, 1].tolist(), rows[:, 2].tolist())
        split: dict[str, Any] = {}
        if "momdp" in header:
            sizes = header["momdp"]
            layout = MomdpLayout(
                data["state_x"], data["state_y"], int(sizes["num_x"]), int(sizes["num_y"])
            )
            split = {"vector_x": data["vector_x"], "layout": layout}
        return cls(
            vectors=data["vectors"],
            actions=data["actions"],
            lower=float(header["lower"]),
            upper=float(header["upper"]),
            history=history,
            method=header.get("method", ""),
            info=header.get("info", {}),
            **split,
        )
