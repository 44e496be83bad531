"""Initial value bounds: the blind-policy lower bound and the MDP / fast-informed upper bounds.

Every iteration here moves monotonically towards its fixed point from the sound side, so
stopping early (on a tolerance or an iteration cap) still gives a valid bound (solvers.md §3-4):

- :func:`blind_lower_bound` iterates ``alpha_a <- R_a + discount T_a alpha_a`` from
  ``min(0, min_s R(s,a)) / (1 - discount)``, which only increases, so every iterate is below
  the value of "always do ``a``" and hence below the optimal value.
- :func:`mdp_upper_bound` and :func:`fast_informed_bound` start from a super-solution and only
  decrease; the fast-informed bound (Hauskrecht 2000) starts from the MDP Q-values.

The three iterations stop on MacQueen's bounds (Puterman 1994, 6.6.3) rather than on
the largest change of a sweep: their operators ``B`` are monotone and move with constants,
``B(x + c) = B(x) + discount c`` for a constant ``c`` (every row of ``T`` holds all its mass,
the negligible part included through its floor or ceiling term), so a sweep that rose by at
least ``m`` everywhere (``B(x) >= x + m``) leaves ``B(x) + m rho / (1 - rho)`` still below
the fixed point (``rho`` the discount times the smallest row mass), and one that fell by at
least ``|M|`` leaves ``B(x) + M rho / (1 - rho)`` still above it. The iteration stops once the
spread of a sweep's changes puts the shifted iterate within the tolerance of the fixed point,
and returns it shifted: on models whose chains reach absorbing states in a few steps
(RockSample: the exit) that takes tens of sweeps where the largest change needed hundreds
(``discount^k`` times the distance of the start). No shift helps a state that an action keeps
for sure (it rises by ``discount^k`` apart from the others), so the blind iteration starts
those at their value. RockSample_11_11 (249,856 states), under load 2-4: blind 53 -> 0.7 s,
MDP 40 -> 5.5 s, and the bounds are as tight or tighter (within the tolerance of the fixed
points, where the largest change left up to ``discount / (1 - discount)`` times it).

Examples
--------
>>> from compiler.ir.examples import tiger
>>> from solver.kernels.solver_model import SolverModel
>>> sm = SolverModel(tiger())
>>> low = blind_lower_bound(sm)
>>> high = fast_informed_bound(sm)
>>> float((low @ sm.b0).max()) <= 19.3711 <= float((high @ sm.b0).max())
True
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from solver.kernels.solver_model import SolverModel


def _stacked_transitions(sm: SolverModel) -> sp.csr_matrix:
    """All ``T_a`` without negligible entries, stacked vertically: ``(|A||S|) x |S|``.

    The negligible transitions (:data:`~solver.kernels.solver_model.NEGLIGIBLE_TRANSITION`)
    are bounded by their mass ``sm.lost`` times the extreme value of the iterate, as in the
    search's backups: the three bounds stay sound and cost a sparse product per sweep.
    """
    return sp.vstack(sm.T_kept, format="csr")


def _lost_flat(sm: SolverModel) -> np.ndarray:
    """``lost[s, a]`` ordered as the rows ``a |S| + s`` of the stacked transitions."""
    return np.zeros(sm.num_actions * sm.num_states) if sm.lost is None else sm.lost.T.ravel()


def _shift_discount(sm: SolverModel, stacked: sp.csr_matrix, lost: np.ndarray) -> float:
    """``rho``: the discount times the smallest row mass of ``T`` (kept plus negligible).

    ``B(x + c)`` moves by ``discount c`` times the row's mass, which is 1 up to round-off;
    taking the smallest keeps MacQueen's shifts sound for rows a little lighter than 1.
    """
    mass = np.asarray(stacked.sum(axis=1)).ravel() + lost
    return sm.discount * min(float(mass.min()), 1.0) if mass.size else 0.0


def _macqueen_factor(rho: float) -> float:
    """``rho / (1 - rho)``: how far a sweep's smallest change carries the iterate."""
    return rho / (1.0 - rho)


def blind_lower_bound(
    sm: SolverModel, *, tolerance: float = 1e-5, max_iterations: int = 10_000
) -> np.ndarray:
    """One alpha vector per action: the value of repeating that action forever.

    Parameters
    ----------
    sm : SolverModel
    tolerance : float
        Stop once the result is within this of the blind values (MacQueen's bound, see the
        module docstring) or a sweep's largest change falls below it.
    max_iterations : int
        Cap on the sweeps (the result stays a lower bound).

    Returns
    -------
    numpy.ndarray, shape (|A|, |S|)

    Examples
    --------
    >>> from compiler.ir.examples import tiger
    >>> round(float(blind_lower_bound(SolverModel(tiger()))[0, 0]), 3)  # listen forever
    -20.0
    """
    n_s, n_a, gamma = sm.num_states, sm.num_actions, sm.discount
    # block-diagonal T: row a*|S|+s holds T_a(s, .) shifted to columns a*|S|..., so one
    # product applies every T_a to its own alpha_a
    block = sp.block_diag(sm.T_kept, format="csr")
    lost = _lost_flat(sm)
    factor = _macqueen_factor(_shift_discount(sm, block, lost))
    start = np.minimum(sm.R.min(axis=0), 0.0) / (1.0 - gamma)
    alpha = np.repeat(start, n_s)  # alpha_a stacked, (A |S|,)
    rewards = sm.R.T.reshape(-1)
    # where "a" keeps its state for sure its value is known: R(s, a) / (1 - discount); no
    # shift helps these states (they rise by discount^k, apart from the others), and starting
    # them there keeps the start below B(start), as R(s, a) / (1 - discount) >= start_a
    kept = np.concatenate([t.diagonal() for t in sm.T_kept]) == 1.0
    alpha[kept] = rewards[kept] / (1.0 - gamma)
    least = np.zeros(n_a)
    for _ in range(max_iterations):
        onward = block @ alpha
        if sm.lost is not None:
            # the left-out transitions lead to states worth at least the action's worst
            onward += lost * np.repeat(alpha.reshape(n_a, n_s).min(axis=1), n_s)
        new = rewards + gamma * onward
        new = np.maximum(new, alpha)  # guards float round-off; the iteration only rises
        rise = (new - alpha).reshape(n_a, n_s)
        alpha = new
        least, most = rise.min(axis=1), rise.max(axis=1)
        # each action's chain is its own: B(alpha_a) >= alpha_a + least_a everywhere, so
        # alpha_a + least_a rho / (1 - rho) is still below its fixed point (module docstring)
        if float(most.max()) < tolerance or float(((most - least) * factor).max()) < tolerance:
            break
    return alpha.reshape(n_a, n_s) + (least * factor)[:, None]


def mdp_upper_bound(
    sm: SolverModel, *, tolerance: float = 1e-5, max_iterations: int = 10_000
) -> np.ndarray:
    """Q-values of the fully observable MDP, ``(|S|, |A|)``; ``max_a Q . b`` bounds ``V*(b)``.

    Parameters
    ----------
    sm : SolverModel
    tolerance : float
        Stop once the result is within this of the MDP's Q-values (MacQueen's bound) or a
        sweep's largest change falls below it.
    max_iterations : int
        Cap on the sweeps (the result stays an upper bound).

    Returns
    -------
    numpy.ndarray, shape (|S|, |A|)

    Examples
    --------
    >>> from compiler.ir.examples import tiger
    >>> q = mdp_upper_bound(SolverModel(tiger()))
    >>> round(float(q[0].max()), 1)  # always open the right door: 10 / (1 - 0.95)
    200.0
    """
    gamma = sm.discount
    stacked = _stacked_transitions(sm)
    start = max(float(sm.R.max()), 0.0) / (1.0 - gamma)
    lost = _lost_flat(sm)
    factor = _macqueen_factor(_shift_discount(sm, stacked, lost))
    q = np.full((sm.num_states, sm.num_actions), start)
    fall = 0.0
    for _ in range(max_iterations):
        value = q.max(axis=1)
        onward = stacked @ value
        if sm.lost is not None:  # the left-out transitions lead somewhere worth at most max V
            onward += lost * value.max()
        new = sm.R + gamma * onward.reshape(sm.num_actions, sm.num_states).T
        new = np.minimum(new, q)
        change = new - q
        q = new
        # B(q) <= q - fall everywhere, so q - fall rho / (1 - rho) is still above the fixed
        # point (module docstring); the spread of the changes bounds what is left
        fall, steepest = -float(change.max()), -float(change.min())
        if steepest < tolerance or (steepest - fall) * factor < tolerance:
            break
    return q - fall * factor


def _informed_operator(sm: SolverModel) -> tuple[sp.csr_matrix, np.ndarray, np.ndarray]:
    """Rows ``(a, s, o)`` of ``T_a(s, s') O_a(s', o)`` as a CSR over ``s'``.

    Returns the matrix and, per row, its action and start state.
    """
    n_s, n_o = sm.num_states, sm.num_observations
    row_keys, cols, vals = [], [], []
    for a, (t_a, o_a) in enumerate(zip(sm.T_kept, sm.O, strict=True)):
        t = t_a.tocoo()
        o_csr = o_a.tocsr()
        lengths = np.diff(o_csr.indptr)[t.col]
        starts = np.repeat(o_csr.indptr[t.col], lengths)
        offsets = np.arange(int(lengths.sum())) - np.repeat(np.cumsum(lengths) - lengths, lengths)
        entry = starts + offsets
        # int64: |A| |S| |O| passes 2**31 on large models (11,385 states x 33 actions x
        # 10^4 observations), and int32 keys wrapped around to negative row indices
        s = np.repeat(t.row, lengths).astype(np.int64)
        row_keys.append((a * n_s + s) * n_o + o_csr.indices[entry])
        cols.append(np.repeat(t.col, lengths))
        vals.append(np.repeat(t.data, lengths) * o_csr.data[entry])
    keys = np.concatenate(row_keys)
    unique_keys, rows = np.unique(keys, return_inverse=True)
    matrix = sp.csr_matrix(
        (np.concatenate(vals), (rows, np.concatenate(cols))), shape=(unique_keys.size, n_s)
    )
    action_state = unique_keys // n_o
    return matrix, action_state // n_s, action_state % n_s


def fast_informed_bound(
    sm: SolverModel,
    *,
    tolerance: float = 1e-5,
    max_iterations: int = 10_000,
    start: np.ndarray | None = None,
) -> np.ndarray:
    """The fast-informed bound: one vector per action, ``(|A|, |S|)``.

    ``alpha_a(s) = R(s,a) + discount sum_o max_a' sum_s' T_a(s,s') O_a(s',o) alpha_a'(s')``
    (negligible transitions bounded by their mass times the largest entry), iterated from
    the MDP Q-values (or ``start``, which must be above the fixed point), which it can only
    lower, until MacQueen's bound puts it within ``tolerance`` of the fixed point or a sweep
    changes no entry by more than ``tolerance`` (module docstring).

    Parameters
    ----------
    sm : SolverModel
    tolerance : float
    max_iterations : int
        Cap on the sweeps (the result stays an upper bound).
    start : numpy.ndarray, shape (|A|, |S|), optional
        Vectors to start from instead of the MDP Q-values.

    Returns
    -------
    numpy.ndarray, shape (|A|, |S|)

    Examples
    --------
    >>> from compiler.ir.examples import tiger
    >>> fib = fast_informed_bound(SolverModel(tiger()))
    >>> bool(fib.max(axis=0)[0] < mdp_upper_bound(SolverModel(tiger()))[0].max())
    True
    """
    gamma = sm.discount
    operator, row_action, row_state = _informed_operator(sm)
    flat_index = row_action * sm.num_states + row_state
    q = mdp_upper_bound(sm, tolerance=tolerance) if start is None else start.T.copy()
    rewards = sm.R.T.reshape(-1)
    lost = _lost_flat(sm)
    size = sm.num_actions * sm.num_states
    # a constant c added to q moves row (a, s) by discount c sum_o sum_s' T O (the same for
    # every a' inside the max) plus discount c lost: MacQueen's shift holds as for the MDP
    mass = np.bincount(flat_index, np.asarray(operator.sum(axis=1)).ravel(), minlength=size)
    factor = _macqueen_factor(gamma * min(float((mass + lost).min()), 1.0) if size else 0.0)
    fall = 0.0
    for _ in range(max_iterations):
        best_next = (operator @ q).max(axis=1)
        future = np.bincount(flat_index, best_next, minlength=size)
        if sm.lost is not None:  # what the negligible transitions lead to, at most
            future += lost * q.max()
        new = (rewards + gamma * future).reshape(sm.num_actions, sm.num_states).T
        new = np.minimum(new, q)
        change = new - q
        q = new
        fall, steepest = -float(change.max()), -float(change.min())
        if steepest < tolerance or (steepest - fall) * factor < tolerance:
            break
    return (q - fall * factor).T.copy()
