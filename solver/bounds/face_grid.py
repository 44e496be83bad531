"""An upper bound from fixed grids on the faces of the simplex that beliefs can reach.

Why: in a compiled robot mission the robot knows where it is and is unsure of a few things
(what the person does, what was said), so every reachable belief lies on one of a few small
faces of the simplex: the waiter's 200 states give 34 faces of at most 7 states. The
sawtooth bound learns each face only from the pairs the search happens to back up (1,500
pairs on one face of the waiter after 20 s, still loose between them). Here every face is
covered by a regular grid at once, and value iteration over the grid points gives a bound
at every belief before the search starts (Lovejoy 1991, "Computationally feasible bounds for
partially observed Markov decision processes"):

1. :func:`support_closure`: the supports beliefs can have. The support of ``tau(b, a, o)``
   depends only on ``supp(b)``, ``a`` and ``o``, so the closure from ``supp(b0)`` is a search
   over sets of states, without beliefs. Models whose closure is too large get no grid.
2. Each face of ``k`` states gets the beliefs ``n / r`` for every composition ``n`` of ``r``
   into ``k`` parts (:func:`compositions`), ``r`` the finest resolution within the budget.
3. :func:`freudenthal`: a belief on a face lies in one simplex of the Freudenthal
   triangulation of its grid, whose ``k`` vertices and barycentric weights come from one sort.
   Because ``V*`` is convex, ``V*(x) <= sum_i w_i V*(g_i) <= sum_i w_i U(g_i)``: bounds at the
   grid points interpolate to a bound everywhere on the face.
4. Value iteration ``U(g) <- min(U(g), max_a R(g, a) + discount sum_o P(o | g, a) U~(tau))``
   from the fast-informed bound, ``U~`` the interpolation: the children's vertices and
   weights are a fixed sparse matrix, so a sweep is one product; every iterate is a valid
   bound, and it converges because the operator is a contraction.

The search (:mod:`solver.search.engine`) takes the minimum of this bound and the sawtooth at
every new edge.

Why this module is long: the four steps above build one bound and share its face and grid
arrays; a third of the module is their description.

Examples
--------
>>> from solver.kernels.solver_model import SolverModel
>>> from solver.bounds.initial import fast_informed_bound
>>> from compiler.ir.examples import tiger
>>> sm = SolverModel(tiger())
>>> grid = FaceGrid.build(sm, fast_informed_bound(sm), point_budget=100)
>>> grid.num_faces, grid.num_points  # tiger beliefs keep both states: one face
(1, 100)
>>> bound = grid.evaluate(np.array([0, 1]), np.array([[0.5], [0.5]]))
>>> 19.3711 <= float(bound[0]) < 19.4  # the optimum is 19.3711, the fast-informed bound 87.2
True
"""

from __future__ import annotations

import time
from itertools import combinations
from math import comb

import numpy as np
import scipy.sparse as sp

from solver.kernels.solver_model import SolverModel

#: Grid points per state of the model (the budget is ``min(MAX_POINTS, this * |S|)``).
POINTS_PER_STATE = 150
#: Most grid points of one model (the waiter's 200 states get 10,000, built in about 2 s).
MAX_POINTS = 10_000
#: Most points on one face (more would only refine 2-state faces that are already fine).
MAX_POINTS_PER_FACE = 1_000
#: No grid when the closure holds more faces than this ...
MAX_FACES = 2_000
#: ... or a face larger than this (a grid of useful resolution would not fit the budget).
MAX_FACE_STATES = 12
#: Value iteration stops once no grid value moves by more than this ...
TOLERANCE = 1e-7
#: ... or after this many sweeps (every iterate is a valid bound).
MAX_SWEEPS = 1_000
#: Grid points whose children are interpolated together while building.
BUILD_BATCH = 256
#: Vertices whose barycentric weight is below this are dropped (ties of fractional parts).
MIN_WEIGHT = 1e-15


def support_closure(
    sm: SolverModel,
    start: np.ndarray,
    *,
    max_faces: int = MAX_FACES,
    max_face_states: int = MAX_FACE_STATES,
) -> list[np.ndarray] | None:
    """Every support a belief reached from one with support ``start`` can have.

    Parameters
    ----------
    sm : SolverModel
    start : numpy.ndarray of int
        Sorted states of the initial belief's support.
    max_faces, max_face_states : int
        Give up (return None) beyond this many faces or a face larger than this.

    Returns
    -------
    list of numpy.ndarray or None
        The supports (sorted state arrays), smallest first.

    Examples
    --------
    >>> from compiler.ir.examples import doorbell
    >>> sm = SolverModel(doorbell(ring_if_present=0.5))  # half the visitors ring
    >>> [face.tolist() for face in support_closure(sm, np.array([0]))]
    [[0], [1], [0, 1]]
    """
    reachable = [_pattern(t) for t in sm.T]
    observable = [_pattern(o) for o in sm.O]
    first = tuple(int(s) for s in start)
    if len(first) > max_face_states:
        return None
    seen = {first}
    todo = [first]
    while todo:
        face = todo.pop()
        for (t_ptr, t_idx), (o_ptr, o_idx) in zip(reachable, observable, strict=True):
            landing = np.unique(np.concatenate([t_idx[t_ptr[s] : t_ptr[s + 1]] for s in face]))
            lengths = o_ptr[landing + 1] - o_ptr[landing]
            if not lengths.any():  # no observation is possible there: no children
                continue
            observations = np.concatenate([o_idx[o_ptr[s] : o_ptr[s + 1]] for s in landing])
            states = np.repeat(landing, lengths)
            order = np.lexsort((states, observations))
            observations, states = observations[order], states[order]
            cuts = np.flatnonzero(np.diff(observations)) + 1
            for child in np.split(states, cuts):
                key = tuple(child.tolist())
                if key in seen:
                    continue
                if len(key) > max_face_states or len(seen) >= max_faces:
                    return None
                seen.add(key)
                todo.append(key)
    return [np.array(face, dtype=np.int64) for face in sorted(seen, key=lambda f: (len(f), f))]


def _pattern(matrix: sp.spmatrix) -> tuple[np.ndarray, np.ndarray]:
    """``(indptr, indices)`` of the non-zeros of a sparse matrix, row by row."""
    csr = sp.csr_matrix(matrix)
    csr.eliminate_zeros()
    return csr.indptr, csr.indices.astype(np.int64)


def compositions(total: int, parts: int) -> np.ndarray:
    """Every way of writing ``total`` as ``parts`` non-negative integers, one per row.

    Examples
    --------
    >>> compositions(2, 2).tolist()
    [[0, 2], [1, 1], [2, 0]]
    """
    if parts == 1:
        return np.array([[total]], dtype=np.int64)
    bars = np.array(list(combinations(range(total + parts - 1), parts - 1)), dtype=np.int64)
    edges = np.concatenate(
        [np.full((len(bars), 1), -1), bars, np.full((len(bars), 1), total + parts - 1)], axis=1
    )
    return np.diff(edges, axis=1) - 1


def resolution(face_states: int, budget: int) -> int:
    """The finest grid resolution ``r`` whose ``C(r + k - 1, k - 1)`` points fit ``budget``.

    Examples
    --------
    >>> resolution(2, 11), resolution(3, 66), resolution(1, 5)
    (10, 10, 1)
    """
    if face_states == 1:
        return 1
    r = 1
    while comb(r + face_states, face_states - 1) <= budget:
        r += 1
    return r


def freudenthal(x: np.ndarray, r: int) -> tuple[np.ndarray, np.ndarray]:
    """Vertices and weights of the grid simplex holding each belief (Freudenthal triangulation).

    With ``y_i = r sum_{j >= i} x_j`` the vertices are ``floor(y)`` plus unit steps taken in
    the order of decreasing fractional parts of ``y``; the weights are the differences of
    those sorted fractional parts (Lovejoy 1991).

    Parameters
    ----------
    x : numpy.ndarray, shape (m, k)
        Beliefs on one face (rows summing to 1).
    r : int
        Grid resolution.

    Returns
    -------
    counts : numpy.ndarray of int64, shape (m, k, k)
        ``counts[i, j]``: the composition of ``r`` (grid point ``counts / r``) of vertex ``j``
        of row ``i``. Vertices of weight 0 may be outside the simplex.
    weights : numpy.ndarray, shape (m, k)
        Barycentric weights (non-negative, summing to 1):
        ``sum_j weights[i, j] counts[i, j] / r == x[i]``.

    Examples
    --------
    >>> counts, weights = freudenthal(np.array([[0.25, 0.75]]), 2)
    >>> counts[0].tolist(), weights[0].tolist()
    ([[1, 1], [0, 2]], [0.5, 0.5])
    """
    m, k = x.shape
    if k == 1:
        return np.full((m, 1, 1), r, dtype=np.int64), np.ones((m, 1))
    y = r * np.cumsum(x[:, ::-1], axis=1)[:, ::-1]
    y[:, 0] = r
    y = np.minimum.accumulate(y, axis=1)  # rounding must not make y increase
    nearest = np.round(y)
    y = np.where(np.abs(y - nearest) < 1e-9, nearest, y)
    base = np.floor(y)
    fraction = y - base
    order = np.argsort(-fraction[:, 1:], axis=1, kind="stable") + 1
    ranked = np.take_along_axis(fraction, order, axis=1)
    weights = np.empty((m, k))
    weights[:, 0] = 1.0 - ranked[:, 0]
    weights[:, 1:-1] = ranked[:, :-1] - ranked[:, 1:]
    weights[:, -1] = ranked[:, -1]
    steps = np.zeros((m, k, k))
    rows = np.arange(m)
    for j in range(1, k):
        steps[rows, j, order[:, j - 1]] = 1.0
    vertices = base[:, None, :] + np.cumsum(steps, axis=1)
    counts = np.concatenate([vertices[:, :, :-1] - vertices[:, :, 1:], vertices[:, :, -1:]], axis=2)
    return counts.astype(np.int64), weights


class FaceGrid:
    """Grid points on the reachable faces, their upper bounds and the interpolation.

    Build with :meth:`build`; :meth:`evaluate` bounds unnormalised beliefs.

    Parameters
    ----------
    faces : list of numpy.ndarray
        The supports (sorted states), as :func:`support_closure` returns them.
    resolutions : list of int
        The grid resolution of each face.
    num_states : int
    """

    def __init__(self, faces: list[np.ndarray], resolutions: list[int], num_states: int):
        self.faces = faces
        self.resolutions = resolutions
        rng = np.random.default_rng(12345)
        # sums of random 64-bit keys identify a support (wrapping sums; a collision between
        # two supports has probability ~2^-64)
        self._state_keys = rng.integers(-(2**62), 2**62, size=num_states, dtype=np.int64)
        self._face_of_key: dict[int, int] = {}
        self._membership = sp.csr_matrix(
            (
                np.ones(sum(f.size for f in faces)),
                np.concatenate(faces),
                np.concatenate([[0], np.cumsum([f.size for f in faces])]),
            ),
            shape=(len(faces), num_states),
        )
        self._point_of: dict[bytes, int] = {}
        self._point_states: list[np.ndarray] = []
        self._point_values: list[np.ndarray] = []
        self._tables = [self._grid_table(f, r) for f, r in zip(faces, resolutions, strict=True)]
        for number, face in enumerate(faces):
            self._face_of_key[int(self._state_keys[face].sum())] = number
        self.values = np.full(len(self._point_states), np.inf)
        self.sweeps = 0
        self.seconds = 0.0  # to build, value iteration included

    @property
    def num_faces(self) -> int:
        """Number of faces with a grid."""
        return len(self.faces)

    @property
    def num_points(self) -> int:
        """Number of distinct grid points (shared sub-face points counted once)."""
        return len(self._point_states)

    def summary(self) -> dict[str, int | float]:
        """``faces``, ``points``, ``sweeps`` and build ``seconds`` (for ``policy.info``)."""
        return {
            "faces": self.num_faces,
            "points": self.num_points,
            "sweeps": self.sweeps,
            "seconds": self.seconds,
        }

    def point(self, index: int) -> tuple[np.ndarray, np.ndarray]:
        """Grid point ``index`` as a sparse belief ``(states, probabilities)``."""
        return self._point_states[index], self._point_values[index]

    # -- construction -------------------------------------------------------------------
    def _grid_table(self, face: np.ndarray, r: int) -> np.ndarray:
        """Point ids of the face's grid, indexed by the mixed-radix code of ``n[:-1]``."""
        k = face.size
        table = np.full((r + 1) ** (k - 1), -1, dtype=np.int64)
        for n in compositions(r, k):
            held = n > 0
            states, values = face[held], n[held] / r
            key = states.tobytes() + np.round(values, 12).tobytes()
            index = self._point_of.get(key)
            if index is None:
                index = len(self._point_states)
                self._point_of[key] = index
                self._point_states.append(states)
                self._point_values.append(values)
            table[self._code(n[None, :-1], r)[0]] = index
        return table

    @staticmethod
    def _code(counts: np.ndarray, r: int) -> np.ndarray:
        """Mixed-radix code of the leading ``k - 1`` counts (last axis)."""
        radix = (r + 1) ** np.arange(counts.shape[-1], dtype=np.int64)
        return (counts * radix).sum(axis=-1)

    def _face_holding(self, states: np.ndarray) -> int:
        """The smallest face holding every one of ``states`` (-1: none)."""
        key = int(self._state_keys[states].sum())
        face = self._face_of_key.get(key)
        if face is None:
            inside = np.asarray(self._membership[:, states].sum(axis=1)).ravel() == states.size
            candidates = np.flatnonzero(inside)
            sizes = np.diff(self._membership.indptr)[candidates]
            face = int(candidates[np.argmin(sizes)]) if candidates.size else -1
            self._face_of_key[key] = face
        return face

    def vertices(
        self, column: np.ndarray, states: np.ndarray, mass: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The grid vertices under unnormalised beliefs given entry by entry, with weights.

        Parameters
        ----------
        column, states, mass : numpy.ndarray, equal length
            Entry ``i`` puts ``mass[i] > 0`` on state ``states[i]`` of belief ``column[i]``;
            entries are sorted by belief (``column`` non-decreasing).

        Returns
        -------
        (belief, point, weight) : three numpy.ndarray of equal length
            Belief ``belief[i]`` has grid vertex ``point[i]`` with weight ``weight[i]``
            (already multiplied by the belief's mass). Beliefs on no face are left out.
        """
        starts = np.flatnonzero(np.diff(column, prepend=-1))
        keys = np.add.reduceat(self._state_keys[states], starts)
        unique_keys, group = np.unique(keys, return_inverse=True)
        face_of_group = np.array(
            [self._face_of_key.get(key, -2) for key in unique_keys.tolist()], dtype=np.int64
        )
        for number in np.flatnonzero(face_of_group == -2):
            first = starts[np.flatnonzero(group == number)[0]]
            last = first + np.searchsorted(column[first:], column[first], side="right")
            face_of_group[number] = self._face_holding(states[first:last])
        face_of_belief = face_of_group[group]
        belief_of_entry = np.repeat(np.arange(starts.size), np.diff(np.append(starts, column.size)))
        out_belief, out_point, out_weight = [], [], []
        for face in np.unique(face_of_belief[face_of_belief >= 0]).tolist():
            beliefs = np.flatnonzero(face_of_belief == face)
            entries = np.flatnonzero(face_of_belief[belief_of_entry] == face)
            face_states, r = self.faces[face], self.resolutions[face]
            row = np.searchsorted(beliefs, belief_of_entry[entries])
            position = np.searchsorted(face_states, states[entries])
            position = np.minimum(position, face_states.size - 1)
            off_face = np.zeros(beliefs.size, dtype=bool)  # only if two supports' keys collide
            off_face[row[face_states[position] != states[entries]]] = True
            x = np.zeros((beliefs.size, face_states.size))
            x[row, position] = mass[entries]
            total = x.sum(axis=1)
            counts, weights = freudenthal(x / total[:, None], r)
            table = self._tables[face]
            codes = np.clip(self._code(counts[:, :, :-1], r), 0, table.size - 1)
            ids = table[codes]
            used = weights > MIN_WEIGHT
            inside = (counts >= 0).all(axis=2) & (counts.sum(axis=2) == r) & (ids >= 0)
            used &= ((inside | ~used).all(axis=1) & ~off_face)[:, None]  # rounding, collisions
            out_belief.append(np.broadcast_to(column[starts][beliefs][:, None], used.shape)[used])
            out_point.append(ids[used])
            out_weight.append((weights * total[:, None])[used])
        if not out_belief:
            empty = np.zeros(0, dtype=np.int64)
            return empty, empty.copy(), np.zeros(0)
        return np.concatenate(out_belief), np.concatenate(out_point), np.concatenate(out_weight)

    def column_vertices(
        self, support: np.ndarray, columns: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """:meth:`vertices` of the columns of a dense ``(n, m)`` block over ``support``."""
        return self.vertices(*_entries(support, columns))

    @classmethod
    def build(
        cls,
        sm: SolverModel,
        planes: np.ndarray,
        *,
        point_budget: int | None = None,
        tolerance: float = TOLERANCE,
        max_sweeps: int = MAX_SWEEPS,
    ) -> FaceGrid | None:
        """The grid bound of ``sm``, or None when its beliefs do not stay on few small faces.

        Parameters
        ----------
        sm : SolverModel
        planes : numpy.ndarray, shape (k, |S|)
            Upper-bound planes (the fast-informed bound): the grid values start at
            ``max_k plane . g`` and only decrease.
        point_budget : int, optional
            Grid points in all; default ``min(MAX_POINTS, POINTS_PER_STATE * |S|)``.
        tolerance, max_sweeps :
            Stopping rule of the value iteration.
        """
        started = time.perf_counter()
        if point_budget is None:
            point_budget = min(MAX_POINTS, POINTS_PER_STATE * sm.num_states)
        faces = support_closure(sm, np.flatnonzero(sm.b0 > 0))
        if faces is None:
            return None
        per_face = _per_face_budget([f.size for f in faces], point_budget)
        grid = cls(faces, [resolution(f.size, per_face) for f in faces], sm.num_states)
        grid._solve(sm, planes, tolerance, max_sweeps)
        grid.seconds = time.perf_counter() - started
        return grid

    def _solve(self, sm: SolverModel, planes: np.ndarray, tolerance: float, sweeps: int) -> None:
        """Value iteration of the grid values (see the module docstring)."""
        count, num_actions = self.num_points, sm.num_actions
        rewards = np.empty((count, num_actions))
        initial = np.empty(count)
        # the children matrix is built batch by batch as CSR blocks (a batch's rows are its
        # own), so the whole matrix never exists as COO triples beside its CSR: that made a
        # transient of about 100 MB on the waiter, ten times the matrix
        data, indices, row_counts = [], [], []
        for first in range(0, count, BUILD_BATCH):
            batch = range(first, min(first + BUILD_BATCH, count))
            columns, states, masses, row_of_column = [], [], [], []
            offset = 0
            for index in batch:
                point_states, point_values = self.point(index)
                succ = sm.successors(point_states, point_values)
                rewards[index] = succ.upper_rewards
                initial[index] = (planes[:, point_states] @ point_values).max()
                column, state, mass = _entries(succ.support, succ.joint)
                columns.append(column + offset)
                states.append(state)
                masses.append(mass)
                row_of_column.append((index - first) * num_actions + succ.actions)
                offset += succ.actions.size
            belief, point, weight = self.vertices(
                np.concatenate(columns), np.concatenate(states), np.concatenate(masses)
            )
            block = sp.csr_matrix(
                (weight, (np.concatenate(row_of_column)[belief], point)),
                shape=(len(batch) * num_actions, count),
            )
            data.append(block.data)
            indices.append(block.indices.astype(np.int32, copy=False))
            row_counts.append(np.diff(block.indptr))
        indptr = np.zeros(count * num_actions + 1, dtype=np.int64)
        np.cumsum(np.concatenate(row_counts), out=indptr[1:])
        children = sp.csr_matrix(
            (np.concatenate(data), np.concatenate(indices), indptr),
            shape=(count * num_actions, count),
        )
        values = initial
        for sweep in range(1, sweeps + 1):
            q = rewards + sm.discount * (children @ values).reshape(count, num_actions)
            new = np.minimum(values, q.max(axis=1))
            change = float((values - new).max())
            values = new
            self.sweeps = sweep
            if change <= tolerance:
                break
        self.values = values

    # -- queries ------------------------------------------------------------------------
    def evaluate(self, support: np.ndarray, columns: np.ndarray) -> np.ndarray:
        """Upper bounds of unnormalised beliefs (``inf`` for a column on no face).

        Parameters
        ----------
        support : numpy.ndarray of int64, shape (n,)
        columns : numpy.ndarray, shape (n, m)

        Returns
        -------
        numpy.ndarray, shape (m,)
            ``mass * U~(column / mass)`` for each column.
        """
        column, point, weight = self.column_vertices(support, columns)
        bound = np.full(columns.shape[1], np.inf)
        if column.size:
            total = np.bincount(column, weight * self.values[point], minlength=bound.size)
            covered = np.bincount(column, minlength=bound.size) > 0
            bound[covered] = total[covered]
        return bound


def _entries(support: np.ndarray, columns: np.ndarray) -> tuple[np.ndarray, ...]:
    """``(column, state, mass)`` of the non-zeros of a dense block, sorted by column."""
    column, row = np.nonzero(columns.T)
    return column, support[row], columns[row, column]


def _per_face_budget(sizes: list[int], total: int) -> int:
    """The largest per-face point budget whose grids hold at most ``total`` points in all."""
    low, high = 1, MAX_POINTS_PER_FACE
    while low < high:
        middle = (low + high + 1) // 2
        points = sum(comb(resolution(k, middle) + k - 1, k - 1) for k in sizes)
        if points <= total:
            low = middle
        else:
            high = middle - 1
    return low
