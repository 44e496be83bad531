"""Seeded Monte Carlo evaluation of a policy on a model, many episodes at a time.

Each step of every episode samples the next state from ``T[a]`` and an observation from
``O[a]``, collects the discounted reward ``R(s, a)``, and lets the controller update: for a
belief policy, the Bayes filter of :mod:`compiler.ir.belief` over the whole batch of beliefs
at once (one matrix product per action taken). State variables marked fully observed
(``Variable.observed``, POMDPX ``fullyObs``) are seen exactly, at the start and after every
step, as in SARSOP's MOMDP simulator: the controller hears their values with the
observation, and beliefs are conditioned on them. The result is the mean discounted return
with the half-width of its 95% confidence interval (Student's t).

What decides the actions is a :class:`Controller`: it is reset for a batch of episodes,
chooses one action per episode, and hears the actions and observations that followed.
:class:`BeliefController` wraps any :class:`~solver.policy.alpha.Policy` (vectorised for
:class:`~solver.policy.alpha.AlphaVectorPolicy`); a finite-state controller only has to keep its
node per episode instead of a belief.

Examples
--------
>>> from compiler.ir.examples import tiger
>>> from solver.policy.alpha import AlphaVectorPolicy
>>> import numpy as np
>>> always_listen = AlphaVectorPolicy(np.zeros((1, 2)), [0])
>>> result = simulate(tiger(), always_listen, episodes=100, horizon=50, seed=1)
>>> round(result.mean, 4), round(result.ci95, 4)  # -(1 - 0.95^50) / (1 - 0.95)
(-18.4611, 0.0)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

import numpy as np
import scipy.sparse as sp

from compiler.ir.belief import DENSE_STATES, BayesFilter
from compiler.ir.model import Model
from solver.policy.alpha import AlphaVectorPolicy, Policy
from solver.policy.momdp import MomdpLayout

#: Beliefs held at once are capped at about this many numbers (episodes x states).
BATCH_ENTRIES = 4_000_000


@runtime_checkable
class Controller(Protocol):
    """What the simulator drives: one decision per episode of a batch, per step."""

    def reset(self, episodes: int, observed: np.ndarray) -> None:
        """Start ``episodes`` new episodes from the model's initial belief.

        ``observed`` is each episode's start value of the fully observed state variables
        (their joint index, :class:`~solver.policy.momdp.MomdpLayout` ``x``; all 0 without any).
        """
        ...

    def act(self) -> np.ndarray:
        """The action index of every episode, shape ``(episodes,)``."""
        ...

    def observe(self, actions: np.ndarray, observations: np.ndarray, observed: np.ndarray) -> None:
        """Advance every episode after ``actions`` produced ``observations``.

        ``observed`` is the new value of the fully observed state variables, as in
        :meth:`reset`.
        """
        ...


class BatchFilter:
    """The simulator's beliefs: the model's :class:`~compiler.ir.belief.BayesFilter` over a
    batch, copies of ``b0``, and conditioning on the fully observed state variables.

    Small models (up to :data:`~compiler.ir.belief.DENSE_STATES` states) keep dense arrays,
    larger ones CSR beliefs (see :mod:`compiler.ir.belief`).

    Parameters
    ----------
    model : Model
    dense : bool, optional
        Force the dense (True) or sparse (False) representation.

    Examples
    --------
    >>> import numpy as np
    >>> from compiler.ir.examples import tiger
    >>> BatchFilter(tiger()).update(np.full((2, 2), 0.5), [0, 0], [0, 1])
    array([[0.85, 0.15],
           [0.15, 0.85]])
    """

    def __init__(self, model: Model, dense: bool | None = None):
        self.model = model
        self.bayes = BayesFilter(model, dense)
        self.dense = self.bayes.dense
        layout = MomdpLayout.of(model)
        #: joint index of the fully observed variables of every state (None without any)
        self.observed_part = None if layout.is_flat else layout.x

    def initial(self, episodes: int) -> Any:
        """``episodes`` copies of ``b0`` (dense array or CSR, as this filter keeps them)."""
        if self.dense:
            return np.tile(self.model.b0, (episodes, 1))
        return sp.csr_matrix(self.model.b0[None, :])[np.zeros(episodes, dtype=np.int64)]

    def condition(self, beliefs: Any, observed: np.ndarray) -> Any:
        """Keep only the states whose fully observed variables have the ``observed`` values.

        Without observed variables (or where nothing would remain) a belief is unchanged.

        Examples
        --------
        >>> import numpy as np
        >>> from compiler.ir.examples import tiger
        >>> BatchFilter(tiger()).condition(np.full((1, 2), 0.5), np.array([0])).tolist()
        [[0.5, 0.5]]
        """
        if self.observed_part is None:
            return beliefs
        observed = np.asarray(observed, dtype=np.int64)
        if sp.issparse(beliefs):
            kept = beliefs.tocsr(copy=True)
            row_of_entry = np.repeat(np.arange(kept.shape[0]), np.diff(kept.indptr))
            matches = self.observed_part[kept.indices] == observed[row_of_entry]
            kept.data = kept.data * matches
            totals = np.asarray(kept.sum(axis=1)).ravel()
            empty = totals <= 0.0
            kept = sp.diags(np.where(empty, 0.0, 1.0 / np.where(empty, 1.0, totals))) @ kept
            if empty.any():  # nothing left: the belief was wrong about x; keep it
                kept = kept + sp.diags(empty.astype(float)) @ beliefs
            kept.eliminate_zeros()
            return kept.tocsr()
        kept = beliefs * (self.observed_part[None, :] == observed[:, None])
        totals = kept.sum(axis=1, keepdims=True)
        empty = totals[:, 0] <= 0.0
        kept[empty] = beliefs[empty]
        return kept / kept.sum(axis=1, keepdims=True)

    def update(self, beliefs: Any, actions: Any, observations: Any) -> Any:
        """Posterior beliefs, shape ``(E, |S|)``: a dense array or CSR, as :meth:`initial`.

        A row whose observation had probability 0 keeps its prediction (renormalised).
        """
        posterior, _ = self.bayes.update(beliefs, actions, np.asarray(observations, np.int64))
        return posterior


class BeliefController:
    """Drive a belief-based :class:`~solver.policy.alpha.Policy` with a Bayes filter per episode.

    Parameters
    ----------
    model : Model
    policy : Policy
        Asked ``policy.action(belief)``; an :class:`AlphaVectorPolicy` is evaluated for the
        whole batch with one matrix product.
    """

    def __init__(self, model: Model, policy: Policy):
        if isinstance(policy, AlphaVectorPolicy) and policy.num_states != model.num_states:
            raise ValueError(
                f"the policy's vectors have {policy.num_states} entries but the model has "
                f"{model.num_states} states"
            )
        self.model = model
        self.policy = policy
        self.filter = BatchFilter(model)
        self.beliefs: Any = self.filter.initial(0)

    def reset(self, episodes: int, observed: np.ndarray) -> None:
        """Every episode starts at ``b0``, conditioned on what is observed of the start."""
        self.beliefs = self.filter.condition(self.filter.initial(episodes), observed)

    def act(self) -> np.ndarray:
        """Best action of every belief."""
        if isinstance(self.policy, AlphaVectorPolicy):
            return self.policy.actions[self.policy.best_vectors(self.beliefs)]
        dense = self.beliefs.toarray() if sp.issparse(self.beliefs) else self.beliefs
        return np.array([self.policy.action(b) for b in dense], dtype=np.int64)

    def observe(self, actions: np.ndarray, observations: np.ndarray, observed: np.ndarray) -> None:
        """Filter every belief with the observation and the observed state variables."""
        updated = self.filter.update(self.beliefs, actions, observations)
        self.beliefs = self.filter.condition(updated, observed)


def sample_rows(matrix: sp.csr_matrix, rows: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Sample one column per requested row of a row-stochastic CSR matrix.

    Parameters
    ----------
    matrix : scipy.sparse.csr_matrix
        Each used row is a probability distribution over columns.
    rows : numpy.ndarray of int
    rng : numpy.random.Generator

    Returns
    -------
    numpy.ndarray of int, shape like ``rows``

    Examples
    --------
    >>> import numpy as np, scipy.sparse as sp
    >>> m = sp.csr_matrix(np.array([[0.0, 1.0, 0.0], [0.5, 0.0, 0.5]]))
    >>> draws = sample_rows(m, np.array([0, 1] * 500), np.random.default_rng(0))
    >>> draws[::2].tolist() == [1] * 500, sorted(set(draws[1::2].tolist()))
    (True, [0, 2])
    """
    sub = matrix[rows]
    if np.any(np.diff(sub.indptr) == 0):
        empty = rows[np.flatnonzero(np.diff(sub.indptr) == 0)[0]]
        raise ValueError(f"row {empty} has no probability mass")
    cumulative = np.cumsum(sub.data)
    starts, ends = sub.indptr[:-1], sub.indptr[1:]
    before = np.where(starts > 0, cumulative[np.maximum(starts - 1, 0)], 0.0)
    totals = cumulative[ends - 1] - before
    targets = before + rng.random(rows.shape[0]) * totals
    positions = np.searchsorted(cumulative, targets, side="right")
    positions = np.clip(positions, starts, ends - 1)  # rounding at a row's end
    return sub.indices[positions]


class RowSampler:
    """Draw one column per requested row of a row-stochastic matrix, again and again.

    Small matrices keep dense cumulative rows (one comparison per draw); large ones sample
    from the CSR data with :func:`sample_rows`.

    Examples
    --------
    >>> import numpy as np, scipy.sparse as sp
    >>> m = sp.csr_matrix(np.array([[0.0, 1.0, 0.0], [0.5, 0.0, 0.5]]))
    >>> RowSampler(m).sample(np.array([0, 0, 0]), np.random.default_rng(0)).tolist()
    [1, 1, 1]
    """

    def __init__(self, matrix: sp.csr_matrix, dense: bool | None = None):
        self.matrix = sp.csr_matrix(matrix)
        rows, cols = self.matrix.shape
        if dense is None:
            dense = cols <= DENSE_STATES and rows * cols <= BATCH_ENTRIES
        self.cumulative: np.ndarray | None = None
        if dense:
            probabilities = self.matrix.toarray()
            self.cumulative = np.cumsum(probabilities, axis=1)
            # rounding may put a draw past the last column with mass: clamp to it
            self.last = cols - 1 - np.argmax(probabilities[:, ::-1] > 0, axis=1)

    def sample(self, rows: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """One column index per entry of ``rows``."""
        if self.cumulative is None:
            return sample_rows(self.matrix, rows, rng)
        cumulative = self.cumulative[rows]
        totals = cumulative[:, -1]
        if np.any(totals <= 0.0):
            raise ValueError(
                f"row {rows[np.flatnonzero(totals <= 0.0)[0]]} has no probability mass"
            )
        targets = rng.random(rows.shape[0]) * totals
        drawn = np.sum(cumulative <= targets[:, None], axis=1)
        return np.minimum(drawn, self.last[rows])


@dataclass
class SimulationResult:
    """Discounted returns of simulated episodes and their summary.

    Attributes
    ----------
    mean : float
        Mean discounted return.
    ci95 : float
        Half-width of the 95% confidence interval of ``mean`` (Student's t).
    returns : numpy.ndarray, shape (episodes,)
        Each episode's discounted return.
    episodes, horizon, seed
        What was run.
    truncation : float
        Bound on the discounted reward beyond ``horizon``:
        ``discount^horizon * max|R| / (1 - discount)``.
    """

    mean: float
    ci95: float
    returns: np.ndarray
    episodes: int
    horizon: int
    seed: int | None
    truncation: float

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready summary (without the per-episode returns)."""
        return {
            "mean": self.mean,
            "ci95": self.ci95,
            "std": float(np.std(self.returns, ddof=1)) if self.episodes > 1 else 0.0,
            "episodes": self.episodes,
            "horizon": self.horizon,
            "seed": self.seed,
            "truncation": self.truncation,
        }


def initial_value(model: Model, policy: Policy) -> float:
    """The policy's own value estimate at ``b0``, with observed variables seen at the start.

    ``sum_x P(x) * policy.value(b0 | x)`` over the values ``x`` of the fully observed state
    variables (just ``policy.value(b0)`` without any): what :func:`simulate` estimates.

    Examples
    --------
    >>> import numpy as np
    >>> from compiler.ir.examples import tiger
    >>> from solver.policy.alpha import AlphaVectorPolicy
    >>> initial_value(tiger(), AlphaVectorPolicy(np.array([[19.3711, 19.3711]]), [0]))
    19.3711
    """
    part = MomdpLayout.of(model).x
    total = 0.0
    for x in np.unique(part[model.b0 > 0]):
        mass = np.where(part == x, model.b0, 0.0)
        weight = float(mass.sum())
        total += weight * policy.value(mass / weight)
    return total


def default_horizon(model: Model, tail: float = 1e-3) -> int:
    """Steps after which the discounted tail ``discount^H max|R| / (1 - discount)`` < ``tail``.

    Examples
    --------
    >>> from compiler.ir.examples import tiger
    >>> default_horizon(tiger())
    283
    """
    if not model.discount < 1.0:
        raise ValueError("an undiscounted model needs an explicit horizon")
    scale = float(np.abs(model.R).max()) / (1.0 - model.discount)
    if scale <= tail:
        return 1
    return int(math.ceil(math.log(tail / scale) / math.log(model.discount)))


def _confidence_half_width(returns: np.ndarray) -> float:
    if returns.size < 2:
        return float("inf")
    from scipy.special import stdtrit  # Student's t quantile, without importing scipy.stats

    quantile = float(stdtrit(returns.size - 1, 0.975))
    return quantile * float(returns.std(ddof=1)) / math.sqrt(returns.size)


def simulate(
    model: Model,
    policy: Policy | Controller,
    *,
    episodes: int = 1000,
    horizon: int | None = None,
    seed: int | None = 0,
) -> SimulationResult:
    """Estimate a policy's expected discounted return from ``b0`` by simulation.

    Parameters
    ----------
    model : Model
    policy : Policy or Controller
        A belief policy (driven through :class:`BeliefController`) or a controller.
    episodes : int
        Number of episodes (>= 1).
    horizon : int, optional
        Steps per episode; by default long enough that the ignored tail is below 1e-3
        (:func:`default_horizon`).
    seed : int, optional
        Seed of the random generator (``None``: fresh entropy).

    Returns
    -------
    SimulationResult

    Examples
    --------
    >>> from compiler.ir.examples import tiger
    >>> from solver.policy.alpha import AlphaVectorPolicy
    >>> import numpy as np
    >>> open_left = AlphaVectorPolicy(np.zeros((1, 2)), [1])
    >>> r = simulate(tiger(), open_left, episodes=2000, horizon=100, seed=3)
    >>> bool(abs(r.mean - (-45 / 0.05) * (1 - 0.95 ** 100)) < r.ci95)
    True
    """
    if episodes < 1:
        raise ValueError("episodes must be at least 1")
    steps = default_horizon(model) if horizon is None else int(horizon)
    if steps < 0:
        raise ValueError("horizon must be non-negative")
    controller = policy if isinstance(policy, Controller) else BeliefController(model, policy)
    rng = np.random.default_rng(seed)
    batch = max(1, BATCH_ENTRIES // model.num_states)
    start_sampler = RowSampler(sp.csr_matrix(model.b0[None, :]))
    transitions = [RowSampler(t) for t in model.T]
    emissions = [RowSampler(o) for o in model.O]
    observed_part = MomdpLayout.of(model).x  # all zeros without fully observed variables
    returns = np.zeros(episodes)
    for start in range(0, episodes, batch):
        count = min(batch, episodes - start)
        states = start_sampler.sample(np.zeros(count, dtype=np.int64), rng)
        controller.reset(count, observed_part[states])
        weight = 1.0
        total = np.zeros(count)
        for _ in range(steps):
            actions = np.asarray(controller.act(), dtype=np.int64)
            total += weight * model.R[states, actions]
            next_states = np.empty_like(states)
            observations = np.empty_like(states)
            for action in np.unique(actions):
                rows = np.flatnonzero(actions == action)
                next_states[rows] = transitions[action].sample(states[rows], rng)
                observations[rows] = emissions[action].sample(next_states[rows], rng)
            controller.observe(actions, observations, observed_part[next_states])
            states = next_states
            weight *= model.discount
        returns[start : start + count] = total
    scale = float(np.abs(model.R).max())
    truncation = (
        model.discount**steps * scale / (1.0 - model.discount) if model.discount < 1 else np.inf
    )
    return SimulationResult(
        mean=float(returns.mean()),
        ci95=_confidence_half_width(returns),
        returns=returns,
        episodes=episodes,
        horizon=steps,
        seed=seed,
        truncation=float(truncation),
    )
