"""The belief DAG of the search solvers, as struct-of-arrays (solvers.md §1, §6).

Nodes are de-duplicated beliefs (hash of the support and of the values rounded to 1e-9, so
near-identical beliefs share a node as SARSOP's heap does). A node, once expanded, owns a
contiguous range of *edges*, one per ``(a, o)`` with ``P(o | b, a) > 1e-10``; each edge caches
the child's lower bound, its best alpha and its upper bound (all already multiplied by
``P(o | b, a)``), and the child's node id once a trial has gone there (-1 before).

Examples
--------
>>> from solver.kernels.solver_model import SolverModel
>>> from compiler.ir.examples import tiger
>>> tree = BeliefTree(SolverModel(tiger()))
>>> root = tree.add_belief(*tree.model_beliefs_root())
>>> tree.expand(root).joint.shape
(2, 6)
>>> tree.add_belief(np.array([0, 1]), np.array([0.5, 0.5])) == root
True
"""

from __future__ import annotations

import hashlib
from collections import OrderedDict

import numpy as np

from solver.growing import GrowingArray, ranges
from solver.kernels.solver_model import SolverModel, Successors, sparse_belief

#: Python's own bytes per cached node (the tuple and four array headers), for the budget.
_PACKED_OVERHEAD = 600


class PackedSuccessors:
    """A node's :class:`Successors` kept compressed: the joint matrix's non-zeros only.

    The joint matrices of the search are 15-20% full (a child lives on the states consistent
    with its observation), so its non-zeros with their flat positions take a quarter of the
    dense bytes; the action, observation and probability of each column are the tree's edge
    arrays already. :meth:`unpack` rebuilds the same matrix, bit for bit.

    Examples
    --------
    >>> from solver.kernels.solver_model import SolverModel
    >>> from compiler.ir.examples import tiger
    >>> sm = SolverModel(tiger())
    >>> succ = sm.successors(np.array([0, 1]), np.array([0.5, 0.5]))
    >>> packed = PackedSuccessors(succ)
    >>> edge_data = succ.actions, succ.observations, succ.probabilities, succ.upper_rewards
    >>> again = packed.unpack(*edge_data)
    >>> bool(np.array_equal(again.joint, succ.joint)), packed.nbytes < 200 + succ.joint.nbytes
    (True, True)
    """

    __slots__ = ("support", "shape", "positions", "values", "rewards")

    def __init__(self, succ: Successors):
        self.support = succ.support
        self.shape = succ.joint.shape
        flat = succ.joint.ravel()
        positions = np.flatnonzero(flat)
        index_type = np.int32 if flat.size < 2**31 else np.int64
        self.positions = positions.astype(index_type)
        self.values = flat[positions]
        self.rewards = succ.rewards

    @property
    def nbytes(self) -> int:
        """Bytes of the arrays held (support, positions, values, rewards)."""
        arrays = (self.support, self.positions, self.values, self.rewards)
        return sum(int(array.nbytes) for array in arrays)

    def unpack(
        self,
        actions: np.ndarray,
        observations: np.ndarray,
        probabilities: np.ndarray,
        upper_rewards: np.ndarray,
    ) -> Successors:
        """The :class:`Successors` again, given the columns' edge data (from the tree)."""
        joint = np.zeros(self.shape)
        joint.ravel()[self.positions] = self.values
        return Successors(
            support=self.support,
            joint=joint,
            actions=actions,
            observations=observations,
            probabilities=probabilities,
            rewards=self.rewards,
            upper_rewards=upper_rewards,
        )


#: Bytes of successor matrices kept for re-use, stored compressed (:class:`PackedSuccessors`).
#: Nodes expanded first are kept (the ones near the root, backed up by most trials). A hit
#: saves little: rebuilding a TagAvoid node's children costs 43 us, unpacking them 21 us, of
#: a backup's 500 us; the old dense cache of 200 MB made a third of TagAvoid's peak memory.
#: 4 MB hold the first ~1,250 nodes of TagAvoid, the ones most trials go through: 1,500
#: trials took 21.2-23.3 s with 4 MB and 23.6-23.7 s with 16 MB (48,405 backups either
#: way), and the peak is 10 MB lower.
SUCCESSOR_CACHE_BYTES = 4 * 2**20
#: ... and the successors of the most recently used nodes are kept as they are, within this
#: budget: a trial asks for a node's successors on its way down (:meth:`BeliefTree.child`)
#: and again when it backs the node up, so on models whose nodes outgrow the packed cache
#: (RockSample_11_11: ~400 kB per node, 2.3 ms to rebuild) every trial step rebuilt them 3
#: times (10,526 rebuilds for 3,774 backups, 60% of the search).
RECENT_SUCCESSORS_BYTES = 32 * 2**20
#: ... and at most this many nodes: a trial's own path is what is asked for again (TagAvoid,
#: 67k backups, and the waiter, 73k: 4 MB of recent successors rebuild under 1% more than
#: 32 MB), so small nodes do not fill the whole budget (RockSample_11_11's ~80 nodes of
#: 400 kB still do).
RECENT_SUCCESSORS_NODES = 128


#: Bytes of the digest a belief is found by (:meth:`BeliefTree.find`).
KEY_DIGEST_BYTES = 16
#: Integer type of the edge arrays (actions, observations, best alphas, pair stamps, child
#: ids are all far below 2^31): half the bytes of int64 where edges are many (the waiter:
#: ~1M edges); the compiled upper backup takes actions and stamps of this type.
EDGE_INDEX = np.int32

#: Edges a pass over many nodes' edges takes at a time (:meth:`BeliefTree.edge_blocks`).
BLOCK_EDGES = 1 << 15

#: A child whose normalised belief is this close (max norm) to its parent's is the parent.
SELF_LOOP_TOLERANCE = 1e-9


def _successors_bytes(succ: Successors) -> int:
    """Bytes of the arrays of ``succ``."""
    return sum(
        int(a.nbytes)
        for a in (succ.support, succ.joint, succ.actions, succ.observations, succ.probabilities)
    )


def self_loops(idx: np.ndarray, vals: np.ndarray, succ: Successors) -> np.ndarray:
    """Mask of the children of ``(idx, vals)`` that are that belief again.

    Robots that wait, or observe nothing new, come back to the same belief; knowing which
    edges loop lets a backup solve the loop in closed form instead of walking around it.

    Examples
    --------
    >>> from solver.kernels.solver_model import SolverModel
    >>> from compiler.ir.examples import tiger
    >>> sm = SolverModel(tiger())
    >>> idx, vals = np.array([0, 1]), np.array([0.5, 0.5])
    >>> self_loops(idx, vals, sm.successors(idx, vals)).tolist()  # opening resets the tiger
    [False, False, True, True, True, True]
    """
    position = np.searchsorted(succ.support, idx)
    inside = position < succ.support.size
    if not inside.all() or not np.array_equal(succ.support[position], idx):
        return np.zeros(succ.actions.size, dtype=bool)
    parent = np.zeros(succ.support.size)
    parent[position] = vals
    children = succ.joint / succ.probabilities
    return np.abs(children - parent[:, None]).max(axis=0) <= SELF_LOOP_TOLERANCE


class BeliefTree:
    """Belief nodes, their edges and per-node bound caches.

    Parameters
    ----------
    sm : SolverModel
    """

    def __init__(self, sm: SolverModel):
        self.sm = sm
        self._keys: dict[bytes, int] = {}
        # beliefs, CSR-like
        self.ptr = GrowingArray(np.int64, [0])
        self.indices = GrowingArray(np.int64)
        self.values = GrowingArray(np.float64)
        # per node
        self.lower = GrowingArray(np.float64)
        self.upper = GrowingArray(np.float64)
        self.lower_stamp = GrowingArray(np.int64)  # alpha positions already compared
        self.lower_epoch = GrowingArray(np.int64)
        self.best_alpha = GrowingArray(np.int64)
        self.edge_start = GrowingArray(np.int64)  # -1 until expanded
        self.edge_count = GrowingArray(np.int64)
        self.upper_action = GrowingArray(np.int64)
        self.visits = GrowingArray(np.int64)
        self.pair = GrowingArray(np.int64)  # id of the node's newest belief-value pair
        self.reward_start = GrowingArray(np.int64)  # R(b, .) of expanded nodes, |A| each
        self.rewards = GrowingArray(np.float64)
        # per edge
        self.edge_action = GrowingArray(EDGE_INDEX)
        self.edge_probability = GrowingArray(np.float64)
        self.edge_lower = GrowingArray(np.float64)
        self.edge_best = GrowingArray(EDGE_INDEX)
        self.edge_upper = GrowingArray(np.float64)
        self.edge_upper_stamp = GrowingArray(EDGE_INDEX)  # next pair id to fold in (-1: new)
        self.edge_child = GrowingArray(EDGE_INDEX)
        self.edge_observation = GrowingArray(EDGE_INDEX)
        self.edge_self = GrowingArray(np.bool_)  # the child is the node's own belief
        self._successors: dict[int, PackedSuccessors] = {}
        self._cached_bytes = 0
        self._recent: OrderedDict[int, Successors] = OrderedDict()
        self._recent_bytes = 0

    def __len__(self) -> int:
        return len(self.lower)

    def model_beliefs_root(self) -> tuple[np.ndarray, np.ndarray]:
        """The model's initial belief as ``(idx, vals)``."""
        return sparse_belief(self.sm.b0)

    # -- nodes ----------------------------------------------------------------------
    @staticmethod
    def _key(idx: np.ndarray, vals: np.ndarray) -> bytes:
        # a 128-bit digest of the support and the rounded values, not the 16 bytes per
        # entry themselves (TagAvoid: 14 MB of keys); a collision (merging two beliefs) has
        # probability about n^2 / 2^129, below 1e-26 for a billion nodes
        text = idx.tobytes() + np.round(vals, 9).tobytes()
        return hashlib.blake2b(text, digest_size=KEY_DIGEST_BYTES).digest()

    def span(self, node: int) -> tuple[int, int]:
        """``(begin, end)``: the node's belief is ``indices[begin:end]``, ``values[begin:end]``.

        Entries are only ever appended, so a span stays valid (the pairs of the upper bound
        keep spans instead of copies).
        """
        return int(self.ptr.raw[node]), int(self.ptr.raw[node + 1])

    def find(self, idx: np.ndarray, vals: np.ndarray) -> int:
        """Node id of the belief, or -1."""
        return self._keys.get(self._key(idx, vals), -1)

    def add_belief(self, idx: np.ndarray, vals: np.ndarray) -> int:
        """Id of the node holding this belief, creating it (unexpanded) if new."""
        key = self._key(idx, vals)
        node = self._keys.get(key)
        if node is not None:
            return node
        node = len(self.lower)
        self._keys[key] = node
        self.indices.extend(idx)
        self.values.extend(vals)
        self.ptr.append(len(self.indices))
        for column, initial in (
            (self.lower, -np.inf),
            (self.upper, np.inf),
            (self.lower_stamp, 0),
            (self.lower_epoch, -1),
            (self.best_alpha, -1),
            (self.edge_start, -1),
            (self.edge_count, 0),
            (self.upper_action, -1),
            (self.visits, 0),
            (self.pair, -1),
            (self.reward_start, -1),
        ):
            column.append(initial)
        return node

    def belief(self, node: int) -> tuple[np.ndarray, np.ndarray]:
        """``(idx, vals)`` of a node (views)."""
        ptr = self.ptr.view()
        lo, hi = ptr[node], ptr[node + 1]
        return self.indices.raw[lo:hi], self.values.raw[lo:hi]

    def dense_belief(self, node: int) -> np.ndarray:
        """The node's belief as a dense vector."""
        out = np.zeros(self.sm.num_states)
        idx, vals = self.belief(node)
        out[idx] = vals
        return out

    # -- expansion ------------------------------------------------------------------
    def is_expanded(self, node: int) -> bool:
        """True once the node's edges exist."""
        return bool(self.edge_start.raw[node] >= 0)

    def expand(self, node: int) -> Successors:
        """Create the node's edges (idempotent) and return its successors."""
        if self.is_expanded(node):
            return self.successors(node)
        succ = self.sm.successors(*self.belief(node))
        m = succ.actions.size
        self.edge_start.raw[node] = len(self.edge_action)
        self.edge_count.raw[node] = m
        self.edge_action.extend(succ.actions)
        self.edge_observation.extend(succ.observations)
        self.edge_probability.extend(succ.probabilities)
        self.edge_lower.extend(np.full(m, -np.inf))
        self.edge_best.extend(np.full(m, -1))
        self.edge_upper.extend(np.full(m, np.inf))
        self.edge_upper_stamp.extend(np.full(m, -1, dtype=EDGE_INDEX))
        loops = self_loops(*self.belief(node), succ)
        self.edge_child.extend(np.where(loops, node, -1))
        self.edge_self.extend(loops)
        self.reward_start.raw[node] = len(self.rewards)
        self.rewards.extend(succ.upper_rewards)  # the tree's Q-values are upper bounds
        self._remember(node, succ)
        if node not in self._successors:
            self._keep_recent(node, succ)
        return succ

    def _remember(self, node: int, succ: Successors) -> None:
        if self._cached_bytes >= SUCCESSOR_CACHE_BYTES:
            return
        packed = PackedSuccessors(succ)
        self._successors[node] = packed
        self._cached_bytes += packed.nbytes + _PACKED_OVERHEAD

    def successors(self, node: int) -> Successors:
        """The node's successors (cached compressed within a memory budget, else recomputed).

        Recomputed ones are kept for the next calls while they are among the most recently
        used within :data:`RECENT_SUCCESSORS_BYTES` (callers never modify them).
        """
        packed = self._successors.get(node)
        if packed is None:
            recent = self._recent.get(node)
            if recent is not None:
                self._recent.move_to_end(node)
                return recent
            succ = self.sm.successors(*self.belief(node))
            self._keep_recent(node, succ)
            return succ
        edges = self.edges(node)
        start = int(self.reward_start.raw[node])
        return packed.unpack(
            self.edge_action.raw[edges].copy(),
            self.edge_observation.raw[edges].copy(),
            self.edge_probability.raw[edges].copy(),
            self.rewards.raw[start : start + self.sm.num_actions].copy(),
        )

    def _keep_recent(self, node: int, succ: Successors) -> None:
        size = _successors_bytes(succ)
        if size > RECENT_SUCCESSORS_BYTES:
            return
        self._recent[node] = succ
        self._recent_bytes += size
        while (
            self._recent_bytes > RECENT_SUCCESSORS_BYTES
            or len(self._recent) > RECENT_SUCCESSORS_NODES
        ):
            _, dropped = self._recent.popitem(last=False)
            self._recent_bytes -= _successors_bytes(dropped)

    def node_rewards(self, node: int) -> np.ndarray:
        """``R(b, a)`` for every action of an expanded node (a view).

        Plus the cap on the negligible transitions' mass (:attr:`Successors.upper_rewards`):
        every Q-value the tree computes from these is an upper bound.
        """
        start = int(self.reward_start.raw[node])
        return self.rewards.raw[start : start + self.sm.num_actions]

    def edges(self, node: int) -> slice:
        """Slice of the node's edges in the edge arrays."""
        start = int(self.edge_start.raw[node])
        return slice(start, start + int(self.edge_count.raw[node]))

    def edge_table(self, nodes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """All edges of the expanded ``nodes`` at once: ``(edges, position in nodes)``.

        Examples
        --------
        >>> from solver.kernels.solver_model import SolverModel
        >>> from compiler.ir.examples import tiger
        >>> tree = BeliefTree(SolverModel(tiger()))
        >>> root = tree.add_belief(*tree.model_beliefs_root())
        >>> _ = tree.expand(root)
        >>> edges, owner = tree.edge_table(np.array([root]))
        >>> edges.tolist(), owner.tolist()
        ([0, 1, 2, 3, 4, 5], [0, 0, 0, 0, 0, 0])
        """
        counts = self.edge_count.raw[nodes]
        owner = np.repeat(np.arange(nodes.size), counts)
        return ranges(self.edge_start.raw[nodes], counts), owner

    def edge_blocks(self, nodes: np.ndarray) -> list[np.ndarray]:
        """``nodes`` cut into consecutive blocks of about :data:`BLOCK_EDGES` edges each.

        Passes over the edges of many nodes go block by block, so that their edge-length
        temporaries stay small (the waiter: ~1M edges; 8 bytes each per array).

        Examples
        --------
        >>> from solver.kernels.solver_model import SolverModel
        >>> from compiler.ir.examples import tiger
        >>> tree = BeliefTree(SolverModel(tiger()))
        >>> tree.expand(tree.add_belief(*tree.model_beliefs_root())).rewards.size
        3
        >>> [block.tolist() for block in tree.edge_blocks(np.array([0]))]
        [[0]]
        """
        if nodes.size == 0:
            return []
        ends = np.cumsum(self.edge_count.raw[nodes])
        cuts = np.searchsorted(ends, np.arange(BLOCK_EDGES, int(ends[-1]), BLOCK_EDGES), "right")
        bounds = [0, *np.unique(cuts).tolist(), nodes.size]
        return [nodes[a:b] for a, b in zip(bounds[:-1], bounds[1:], strict=True) if b > a]

    def child(self, node: int, edge: int) -> int:
        """Node id of the child behind ``edge`` (global edge index), creating it if needed."""
        child = int(self.edge_child.raw[edge])
        if child >= 0:
            return child
        succ = self.successors(node)
        idx, vals = succ.child_belief(edge - int(self.edge_start.raw[node]))
        child = self.add_belief(idx, vals)
        self.edge_child.raw[edge] = child
        return child
