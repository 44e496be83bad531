"""Write a :class:`~compiler.ir.model.Model` as POMDPX, recovering its factored structure.

The IR holds flat matrices; this module asks :mod:`compiler.formats.factoring` whether each
``T[a]`` row (and ``b0``) is the product of its per-variable marginals. If so, every state
variable gets one ``<CondProb>`` over the parents it really depends on
(:func:`~compiler.formats.factoring.drop_independent_axes` on the table over ``(action, state
variables..., value)``); otherwise the states are written as one joint ``<StateVar>``. The
observations get the same treatment, and ``R`` becomes one ``<Func>`` over its true parents.

A table is written as one ``-``-enumerated Entry when it is dense enough, as ``identity``
where a variable keeps its value under an action, and otherwise one Entry per non-zero.
Tables too large to build densely (more than :data:`DENSE_LIMIT` numbers) keep every parent
and are written from the sparse matrices directly.
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterator
from dataclasses import dataclass
from xml.sax.saxutils import escape, quoteattr

import numpy as np
import scipy.sparse as sp

from compiler.atomic import atomic_text
from compiler.formats.factoring import drop_independent_axes, factors, indicators, marginals
from compiler.formats.lexical import NameRule, positional, shortest
from compiler.formats.preflight import require_well_formed
from compiler.ir.model import Model
from compiler.ir.space import FactoredSpace

#: POMDPX tokens: no white space; the table keywords are case-insensitive for SARSOP
_RESERVED = frozenset(
    w for word in ("null", "identity", "uniform") for w in (word, word.upper(), word.title())
)
POMDPX_NAMES = NameRule(invalid=r"[^A-Za-z0-9_.\-]+", strip="", reserved=_RESERVED)
NAMES_HEADER = "pomdpc-names:"
#: two numbers closer than this are equal when recovering structure (parents, identity): the
#: read-back model then equals the written one within Model.allclose's default tolerance
ATOL = 1e-12
#: largest dense conditional table (numbers) built to find a variable's true parents
DENSE_LIMIT = 20_000_000


@dataclass
class Axis:
    """One parent or child of a written factor: its POMDPX name and value names."""

    name: str
    values: list[str]


def written_spaces(spaces: dict[str, FactoredSpace], layout: dict[str, str]) -> dict:
    """The spaces as a file written with ``layout`` declares them (mangled value names).

    Examples
    --------
    >>> from compiler.ir.space import Variable
    >>> S = FactoredSpace([Variable("room", ("a b", "c")), Variable("lamp", ("on", "off"))])
    >>> written_spaces({"states": S}, {"states": "joint"})["states"].names()[:2]
    ['a_b_on', 'a_b_off']
    """
    out = {}
    for key, space in spaces.items():
        if layout.get(key, "factored") == "joint" and not space.is_flat:
            out[key] = FactoredSpace.flat(POMDPX_NAMES.unique(space.names()), key[:-1])
        else:
            out[key] = FactoredSpace(
                [type(v)(v.name, tuple(POMDPX_NAMES.unique(v.values))) for v in space.variables]
            )
    return out


def write_pomdpx(model: Model, path: str | os.PathLike[str]) -> None:
    """Check ``model`` and write it (see the module docstring) to ``path`` atomically."""
    require_well_formed(model, "pomdpx")
    with atomic_text(path) as handle:
        for chunk in _document(model):
            handle.write(chunk)


def _factored(matrices: list[sp.csr_matrix], space: FactoredSpace) -> bool:
    if space.is_flat:
        return True
    onehots = indicators(space)
    return all(factors(m, space, marginals(m, space, onehots), atol=ATOL) for m in matrices)


def _document(model: Model) -> Iterator[str]:
    S, Z = model.states, model.observations
    states_factored = _factored(model.T, S) and _factored([sp.csr_matrix(model.b0)], S)
    obs_factored = _factored(model.O, Z)
    layout = {
        "states": "factored" if states_factored else "joint",
        "observations": "factored" if obs_factored else "joint",
        "actions": "joint",  # SARSOP reads one ActionVar: a factored action space is joined
    }
    spaces = {"states": S, "actions": model.actions, "observations": Z}
    declared = written_spaces(spaces, layout)
    names: set[str] = set()
    stems = POMDPX_NAMES.unique([v.name for v in declared["states"].variables], names)
    prev = [
        Axis(f"{s}_0", list(v.values))
        for s, v in zip(stems, declared["states"].variables, strict=True)
    ]
    curr = [Axis(f"{s}_1", a.values) for s, a in zip(stems, prev, strict=True)]
    names.update(a.name for a in prev + curr)
    obs = [
        Axis(n, list(v.values))
        for n, v in zip(
            POMDPX_NAMES.unique([v.name for v in declared["observations"].variables], names),
            declared["observations"].variables,
            strict=True,
        )
    ]
    action_variable = model.actions.variables[0].name if model.actions.is_flat else "action"
    (action_name,) = POMDPX_NAMES.unique([action_variable], names)
    action = Axis(action_name, list(declared["actions"].variables[0].values))
    (reward_name,) = POMDPX_NAMES.unique(["reward"], names)
    observed = (
        [v.observed for v in S.variables]
        if states_factored
        else [S.is_flat and S.variables[0].observed]
    )

    header = {
        "states": S.to_json(),
        "actions": model.actions.to_json(),
        "observations": Z.to_json(),
        "layout": layout,
        "sense": model.sense,
    }
    yield '<?xml version="1.0" encoding="UTF-8"?>\n'
    (model_id,) = POMDPX_NAMES.unique([model.name])
    yield f'<pomdpx version="1.0" id={quoteattr(model_id)}>\n'
    yield f"<Description>{escape(NAMES_HEADER)} {escape(json.dumps(header, separators=(',', ':')))}"
    yield "</Description>\n"
    yield f"<Discount>{positional(model.discount)}</Discount>\n<Variable>\n"
    for p, c, fully in zip(prev, curr, observed, strict=True):
        yield (
            f"<StateVar vnamePrev={quoteattr(p.name)} vnameCurr={quoteattr(c.name)} "
            f'fullyObs="{"true" if fully else "false"}"><ValueEnum>{_tokens(p.values)}'
            "</ValueEnum></StateVar>\n"
        )
    for o in obs:
        yield f"<ObsVar vname={quoteattr(o.name)}><ValueEnum>{_tokens(o.values)}"
        yield "</ValueEnum></ObsVar>\n"
    yield f"<ActionVar vname={quoteattr(action.name)}><ValueEnum>{_tokens(action.values)}"
    yield f"</ValueEnum></ActionVar>\n<RewardVar vname={quoteattr(reward_name)}/>\n</Variable>\n"

    yield "<InitialStateBelief>\n"
    belief = model.b0.reshape(1, -1)
    for i, p in enumerate(prev):
        vector = _marginal_rows(belief, S, i) if states_factored else sp.csr_matrix(belief)
        yield from _cond_prob(p, [], vector.toarray().ravel(), action=action)
    yield "</InitialStateBelief>\n<StateTransitionFunction>\n"
    for i, c in enumerate(curr):
        parents, table = _conditional(
            model.T, S, i if states_factored else None, action, prev, own=i
        )
        own = prev[i] if parents and parents[-1] is prev[i] else None
        yield from _cond_prob(c, parents, table, action=action, own=own)
    yield "</StateTransitionFunction>\n<ObsFunction>\n"
    for j, o in enumerate(obs):
        parents, table = _conditional(
            model.O, Z, j if obs_factored else None, action, curr, own=None
        )
        yield from _cond_prob(o, parents, table, action=action)
    yield "</ObsFunction>\n<RewardFunction>\n"
    yield from _reward(model, action, prev, reward_name)
    yield "</RewardFunction>\n</pomdpx>\n"


def _tokens(values: list[str]) -> str:
    return escape(" ".join(values))


def _marginal_rows(matrix: np.ndarray | sp.spmatrix, space: FactoredSpace, i: int) -> sp.csr_matrix:
    """Per row of ``matrix`` (over ``space``), the marginal over variable ``i`` (sparse)."""
    if space.is_flat:
        return sp.csr_matrix(matrix)
    return sp.csr_matrix(sp.csr_matrix(matrix) @ indicators(space)[i])


def _conditional(
    matrices: list[sp.csr_matrix],
    space: FactoredSpace,
    variable: int | None,
    action: Axis,
    state_axes: list[Axis],
    own: int | None,
) -> tuple[list[Axis], np.ndarray | sp.csr_matrix]:
    """Parents and table of one child: dense over ``(parents..., child)`` when small enough,
    else a CSR matrix over (action, every state variable) rows.

    ``matrices[a]`` has one row per (flat) state; ``variable`` picks the child variable of
    ``space`` (``None``: the whole space is one joint child). ``state_axes`` are the state
    variables as parents (``_0`` for T, ``_1`` for O); ``own`` is the child's own state
    variable, put last among the parents so that ``identity`` can be written.
    """
    per_action = [
        _marginal_rows(m, space, variable) if variable is not None else sp.csr_matrix(m)
        for m in matrices
    ]
    sizes = [len(a.values) for a in state_axes]
    n_child = per_action[0].shape[1]
    if len(per_action) * int(np.prod(sizes)) * n_child > DENSE_LIMIT:
        return [action, *state_axes], sp.csr_matrix(sp.vstack(per_action))
    dense = np.stack([m.toarray() for m in per_action]).reshape(len(per_action), *sizes, n_child)
    kept, reduced = drop_independent_axes(dense, 1 + len(sizes), atol=ATOL)
    axes = [action, *state_axes]
    parents = [axes[k] for k in kept]
    if own is not None and (1 + own) in kept and kept[-1] != 1 + own:
        at = kept.index(1 + own)
        reduced = np.moveaxis(reduced, at, len(kept) - 1)
        parents.append(parents.pop(at))
    return parents, reduced


def _cond_prob(
    child: Axis | str,
    parents: list[Axis],
    table: np.ndarray | sp.csr_matrix,
    *,
    action: Axis,
    own: Axis | None = None,
    func: bool = False,
) -> Iterator[str]:
    """One ``<CondProb>`` (or, with ``func``, a ``<Func>`` whose table has one column)."""
    tag = "Func" if func else "CondProb"
    name = child if isinstance(child, str) else child.name
    child_values = None if func else child.values
    parent_text = " ".join(p.name for p in parents) or "null"
    yield f"<{tag}><Var>{escape(name)}</Var><Parent>{escape(parent_text)}</Parent>"
    yield '<Parameter type="TBL">\n'
    if sp.issparse(table):  # too big to reduce: parents are (action, every state variable)
        block = table.shape[0] // len(action.values)
        for k, value in enumerate(action.values):
            rows = sp.csr_matrix(table[k * block : (k + 1) * block])
            if own is not None and parents[-1] is own and _is_identity(rows, len(own.values)):
                tokens = [value] + ["*"] * (len(parents) - 2) + ["-", "-"]
                yield _entry(tokens, "identity", "ProbTable")
            else:
                yield from _entries(
                    parents[1:], child_values, rows, [value] + [None] * (len(parents) - 1)
                )
    elif parents and parents[0] is action:  # one group of Entries per action
        for k, value in enumerate(action.values):
            yield from _block(parents[1:], child_values, table[k], own, [value])
    else:
        yield from _block(parents, child_values, table, own, [])
    yield f"</Parameter></{tag}>\n"


def _block(
    parents: list[Axis],
    child_values: list[str] | None,
    table: np.ndarray,
    own: Axis | None,
    prefix: list[str],
) -> Iterator[str]:
    """Entries of a dense table over ``(parents..., child)``: ``*`` for the parents it does
    not depend on, ``identity`` where the child copies ``own``."""
    kept, reduced = drop_independent_axes(table, len(parents), atol=ATOL)
    template: list[str | None] = prefix + ["*"] * len(parents)
    for k in kept:
        template[len(prefix) + k] = None
    kept_parents = [parents[k] for k in kept]
    n_child = table.shape[-1]
    if own is not None and kept_parents == [own] and reduced.shape == (n_child, n_child):
        if np.allclose(reduced, np.eye(n_child), rtol=0.0, atol=ATOL):
            yield _entry([t or "-" for t in template] + ["-"], "identity", "ProbTable")
            return
    rows = sp.csr_matrix(np.atleast_1d(reduced).reshape(-1, n_child))
    yield from _entries(kept_parents, child_values, rows, template)


def _is_identity(rows: sp.csr_matrix, n: int) -> bool:
    """Row ``r`` is the unit vector of ``r mod n`` (the own variable is the last parent)."""
    if rows.shape[1] != n or rows.nnz != rows.shape[0]:
        return False
    return bool(
        np.array_equal(np.diff(rows.indptr), np.ones(rows.shape[0], dtype=rows.indptr.dtype))
        and np.array_equal(rows.indices, np.arange(rows.shape[0]) % n)
        and np.allclose(rows.data, 1.0, rtol=0.0, atol=ATOL)
    )


def _entries(
    parents: list[Axis],
    child_values: list[str] | None,
    table: sp.csr_matrix,
    template: list[str | None],
) -> Iterator[str]:
    """Entries for ``table`` (rows: configurations of ``parents``, last fastest).

    ``template`` holds the Instance's leading tokens, ``None`` where a parent's value goes.
    Dense enough tables are one ``-``-enumerated Entry, others one Entry per non-zero.
    """
    tag = "ProbTable" if child_values is not None else "ValueTable"
    child = ["-"] if child_values is not None else []
    if table.nnz == 0:
        return
    if child_values is not None:  # a marginal may exceed 1 by an ulp; the schema allows <= 1
        table = table.minimum(1.0) if table.data.max() > 1.0 else table
    if table.shape[0] * table.shape[1] <= max(64, 4 * table.nnz):
        values = " ".join(shortest(x) for x in table.toarray().ravel().tolist())
        yield _entry([t or "-" for t in template] + child, values, tag)
        return
    slots = [i for i, t in enumerate(template) if t is None]
    rows = np.repeat(np.arange(table.shape[0]), np.diff(table.indptr))
    digits = np.unravel_index(rows, [len(p.values) for p in parents]) if parents else ()
    columns = [
        [parent.values[d] for d in column.tolist()]
        for parent, column in zip(parents, digits, strict=True)
    ]
    tokens = list(template)
    for k, (col, value) in enumerate(zip(table.indices.tolist(), table.data.tolist(), strict=True)):
        for slot, column in zip(slots, columns, strict=True):
            tokens[slot] = column[k]
        last = [child_values[col]] if child_values is not None else []
        yield _entry(tokens + last, shortest(value), tag)


def _entry(tokens: list[str], table: str, tag: str) -> str:
    return f"<Entry><Instance>{_tokens(tokens)}</Instance><{tag}>{table}</{tag}></Entry>\n"


def _reward(model: Model, action: Axis, prev: list[Axis], reward_name: str) -> Iterator[str]:
    """One Func over the action and the state variables R depends on."""
    sizes = [len(p.values) for p in prev]
    table = model.R.T.reshape(model.num_actions, *sizes, 1)  # action, state axes..., value
    kept, reduced = drop_independent_axes(table, 1 + len(sizes), atol=ATOL)
    axes = [action, *prev]
    parents = [axes[k] for k in kept]
    if not kept or kept[0] != 0:  # keep the action: SARSOP wants a parent, and it is cheap
        parents = [action, *parents]
        reduced = np.broadcast_to(reduced, (model.num_actions, *reduced.shape))
    if not np.any(reduced):  # all zero: one explicit zero, so the Func has a table
        yield f"<Func><Var>{escape(reward_name)}</Var><Parent>{escape(action.name)}</Parent>"
        yield '<Parameter type="TBL">\n'
        yield _entry(["*"], "0.0", "ValueTable")
        yield "</Parameter></Func>\n"
        return
    yield from _cond_prob(reward_name, parents, np.asarray(reduced), action=action, func=True)
