"""Sparse RDDL CPFs for joint (unfactorable) tables, and the rule that picks them.

pyRDDLGym grounds every entry of every non-fluent table, so the dense joint CPF
``state' = Discrete(state_t, @v : TRANS_state(state, act, @v), ...)`` costs ``|S| |A| |S|``
ground entries even when each row of ``T[a]`` has one or two non-zeros (RockSample_5_7:
123 million). The sparse encoding numbers the non-zeros of each row by *slots*
``@k1 .. @kK`` (``K`` = most non-zeros in any row of any action) and stores two tables::

    TRANS_state_VALUE(state_t, act_t, state_slot_t) : { non-fluent, state_t, default = @s };
    TRANS_state_PROB(state_t, act_t, state_slot_t)  : { non-fluent, real, default = 0.0 };
    state' = TRANS_state_VALUE(state, act,
                               Discrete_{?k : state_slot_t} TRANS_state_PROB(state, act, ?k));

pyRDDLGym draws the slot from the row's probabilities (checking, as for any ``Discrete``,
that they sum to 1 with ``np.allclose``) and looks the next value up in the nested fluent.
Slots past a row's non-zeros have probability 0. Observations work alike over the primed
state (``OBS_obs_VALUE(state', act, Discrete_{?k : obs_slot_t} OBS_obs_PROB(state', act, ?k))``);
no interm fluent is needed, which matters there since an interm fluent may not read a primed
state fluent. Both constructs (enum-valued non-fluents, a ``Discrete_{?k : t}`` nested as a
fluent's argument) are in pyRDDLGym's grammar, tracer and sampler (checked on 2.7).

Cost model (:func:`costs`, :class:`Cost`; per table): with ``R`` parent rows, ``A`` actions,
``C`` child values, ``K`` slots and ``nnz`` stored non-zeros,

* dense:  ``R A C`` ground entries; written: the entries that differ from the table's most
  frequent value (its default), at most ``nnz``;
* sparse: ``2 R A K`` ground entries; written: the VALUE and PROB entries that differ from
  their tables' defaults (at most ``2 nnz``).

pyRDDLGym's ``make()`` time is about 1 us per ground entry plus 38 us per written (parsed)
entry (least-squares fits on pyRDDLGym 2.7, see :data:`PARSE_WEIGHT`), so an encoding costs
``ground + PARSE_WEIGHT * written`` and the cheaper one wins, dense on ties. Costs are compared
before the parents a table ignores are dropped, which divides both encodings' counts by the
same factor. A dense table too big to densify (:data:`~.rddl_tables.DENSE_LIMIT`) writes all
its ``nnz``; that only matters when ``dense`` is forced. Factored models never get here: their
per-variable tables are small already.

Examples
--------
>>> import scipy.sparse as sp
>>> from compiler.ir.space import FactoredSpace
>>> moves = [sp.csr_matrix(np.roll(np.eye(50), 1, axis=1))]      # one non-zero per row
>>> choose(moves), choose([sp.csr_matrix(np.full((50, 50), 0.02))])
('sparse', 'dense')
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import scipy.sparse as sp

from compiler.formats.factoring import drop_independent_axes
from compiler.formats.rddl.tables import Cpf, Fluent, Names, Table, array_table, joint_conditional
from compiler.ir.space import FactoredSpace

#: One written (parsed) entry costs about this many ground entries in pyRDDLGym 2.7: least
#: squares fits of ``make()`` CPU times of ten dense and sparse exports (RockSample_4_4,
#: Hallway, tiger-grid, machine, sunysb; ``benchmarks/exports.py --calibrate``) gave 0.8-1.0 us
#: per ground entry and 37-38 us per written entry (ratios 36 and 49 in two runs).
PARSE_WEIGHT = 40

ENCODINGS = ("auto", "dense", "sparse")


@dataclass(frozen=True)
class Slots:
    """The non-zeros of per-action matrices, numbered per row.

    Attributes
    ----------
    value : numpy.ndarray
        ``(rows, actions, K)`` column index of each slot (padding slots hold the most frequent
        column, so that they cost no written entry).
    prob : numpy.ndarray
        ``(rows, actions, K)`` probability of each slot (0 for padding).
    """

    value: np.ndarray
    prob: np.ndarray

    @property
    def k(self) -> int:
        return self.prob.shape[-1]


def _clean(mats: Sequence[sp.spmatrix]) -> list[sp.csr_matrix]:
    """CSR copies without stored zeros, columns sorted within each row."""
    csrs = []
    for m in mats:
        csr = sp.csr_matrix(m, copy=True)
        csr.eliminate_zeros()
        csr.sort_indices()
        csrs.append(csr)
    return csrs


def _slot_count(csrs: Sequence[sp.csr_matrix]) -> int:
    """``K``: the most non-zeros in any row of any matrix (at least 1)."""
    return max(1, max(int(np.diff(c.indptr).max(initial=0)) for c in csrs))


def slots(mats: Sequence[sp.spmatrix]) -> Slots:
    """Number the non-zeros of each row of each matrix (columns in increasing order).

    Parameters
    ----------
    mats : sequence of sparse matrices
        One ``(rows, C)`` matrix per action.

    Returns
    -------
    Slots

    Examples
    --------
    >>> s = slots([sp.csr_matrix([[0.0, 0.5, 0.5], [0.0, 0.0, 1.0]])])
    >>> s.value[:, 0].tolist(), s.prob[:, 0].tolist()
    ([[1, 2], [2, 2]], [[0.5, 0.5], [1.0, 0.0]])
    """
    csrs = _clean(mats)
    rows, k = csrs[0].shape[0], _slot_count(csrs)
    value = np.full((rows, len(csrs), k), -1, dtype=np.int64)
    prob = np.zeros((rows, len(csrs), k))
    for a, csr in enumerate(csrs):
        row_of = np.repeat(np.arange(rows), np.diff(csr.indptr))
        position = np.arange(csr.nnz) - csr.indptr[row_of]
        value[row_of, a, position] = csr.indices
        prob[row_of, a, position] = csr.data
    padding = value < 0
    if padding.any():
        value[padding] = int(np.bincount(value[~padding]).argmax()) if (~padding).any() else 0
    return Slots(value, prob)


def _written(total: int, stored: np.ndarray) -> int:
    """Entries left to write in a table of ``total`` entries whose non-zeros are ``stored``
    once its most frequent value is the default (as :func:`~.rddl_tables.most_frequent`)."""
    _, counts = np.unique(stored[stored != 0], return_counts=True)
    zeros = total - int(np.count_nonzero(stored))
    return total - max(zeros, int(counts.max(initial=0)))


class Cost(NamedTuple):
    """What one encoding of a table costs pyRDDLGym: entries it grounds and entries it parses."""

    ground: int
    written: int

    @property
    def total(self) -> int:
        """Ground entries plus :data:`PARSE_WEIGHT` per written entry."""
        return self.ground + PARSE_WEIGHT * self.written


def costs(mats: Sequence[sp.spmatrix]) -> dict[str, Cost]:
    """The cost of each encoding of one joint table (see the module docstring), counted from
    the stored non-zeros alone (without building the slots).

    The sparse VALUE table holds the column of each non-zero and, in padding slots, the most
    frequent column, its default: its written entries are the non-zeros in other columns.

    Examples
    --------
    >>> c = costs([sp.csr_matrix(np.eye(4))])
    >>> c["dense"], c["dense"].total, c["sparse"], c["sparse"].total
    (Cost(ground=16, written=4), 176, Cost(ground=8, written=3), 128)
    """
    csrs = _clean(mats)
    rows, columns = csrs[0].shape
    total = rows * len(csrs) * columns
    slot_total = rows * len(csrs) * _slot_count(csrs)
    stored = np.concatenate([c.data for c in csrs])
    columns_used = np.bincount(np.concatenate([c.indices for c in csrs]), minlength=1)
    value_written = stored.size - int(columns_used.max())
    return {
        "dense": Cost(total, _written(total, stored)),
        "sparse": Cost(2 * slot_total, _written(slot_total, stored) + value_written),
    }


def choose(mats: Sequence[sp.spmatrix]) -> str:
    """``'sparse'`` if the sparse encoding of the table is strictly cheaper, else ``'dense'``.

    Examples
    --------
    >>> choose([sp.csr_matrix(np.eye(3))]), choose([sp.csr_matrix(np.full((2, 2), 0.5))])
    ('sparse', 'dense')
    """
    cost = costs(mats)
    return "sparse" if cost["sparse"].total < cost["dense"].total else "dense"


class SparseCpf:
    """``child = VALUE(parents, Discrete_{?k : slot_t} PROB(parents, ?k))``."""

    encoding = "sparse"

    def __init__(
        self, value: Table, prob: Table, args: list[str], slot: Fluent, child: Fluent
    ) -> None:
        self.value = value
        self.prob = prob
        self.args = args
        self.slot = slot
        self.child = child

    @property
    def tables(self) -> list[Table]:
        return [self.value, self.prob]

    @property
    def types(self) -> list[Fluent]:
        return [self.slot]

    def expression(self) -> str:
        draw = f"Discrete_{{?k : {self.slot.type_name}}} {self.prob.call([*self.args, '?k'])}"
        return self.value.call([*self.args, draw])


def sparse_cpf(
    table_names: tuple[str, str],
    found: Slots,
    row_space: FactoredSpace,
    parents: list[Fluent],
    args: list[str],
    child: Fluent,
    slot: Fluent,
) -> SparseCpf:
    """The sparse CPF of ``child`` from its slots, with the parents it ignores dropped;
    ``table_names`` are those of its VALUE and PROB tables."""
    actions = found.prob.shape[1]
    both = np.stack([found.prob, found.value.astype(np.float64)], axis=-1)
    shaped = both.reshape(*row_space.sizes, actions, found.k, 2)
    kept, reduced = drop_independent_axes(shaped, len(parents))
    params = [parents[i] for i in kept] + [slot]
    value_name, prob_name = table_names
    value = array_table(value_name, reduced[..., 1].astype(np.int64), params, values_of=child)
    prob = array_table(prob_name, reduced[..., 0], params)
    return SparseCpf(value, prob, [args[i] for i in kept], slot, child)


def joint_cpf(
    name: str,
    mats: Sequence[sp.csr_matrix],
    row_space: FactoredSpace,
    parents: list[Fluent],
    args: list[str],
    child: Fluent,
    names: Names,
    encoding: str = "auto",
) -> Cpf | SparseCpf:
    """The CPF of a joint ``child`` in the cheaper (or the requested) encoding.

    Parameters
    ----------
    name : str
        Table name (``TRANS_state``); the sparse tables add ``_VALUE`` and ``_PROB``.
    mats : sequence of CSR matrices
        Per action, rows = flat elements of ``row_space``, columns = the child's values.
    row_space : FactoredSpace
        The space the rows enumerate (one digit per parent state fluent).
    parents : list of Fluent
        The state fluents of ``row_space`` followed by the action fluent.
    args : list of str
        How the CPF reads each parent (``state`` or ``state'``, ``act``).
    child : Fluent
        The fluent the CPF defines.
    names : Names
        The export's namespace, where a sparse CPF reserves its table and slot names.
    encoding : {'auto', 'dense', 'sparse'}
        ``'auto'`` applies :func:`choose`.

    Returns
    -------
    Cpf or SparseCpf

    Examples
    --------
    >>> s = FactoredSpace.flat(["a", "b"]); state = Fluent("state", "state_t", ("a", "b"))
    >>> act = Fluent("act", "act_t", ("go",))
    >>> cpf = joint_cpf("T", [sp.csr_matrix(np.eye(2))], s, [state, act], ["state", "act"],
    ...                 state, Names(), "sparse")
    >>> cpf.expression()
    'T_VALUE(state, Discrete_{?k : state_slot_t} T_PROB(state, ?k))'
    """
    if encoding not in ENCODINGS:
        raise ValueError(f"encoding must be one of {ENCODINGS}, got {encoding!r}")
    if encoding == "dense" or (encoding == "auto" and choose(mats) == "dense"):
        return joint_conditional(name, mats, row_space, parents, args, child)
    found = slots(mats)
    slot_names = [f"k{i + 1}" for i in range(found.k)]
    slot = names.fluent(names.identifier(f"{child.name}_slot"), slot_names)
    tables = (names.identifier(f"{name}_VALUE"), names.identifier(f"{name}_PROB"))
    return sparse_cpf(tables, found, row_space, parents, args, child, slot)
