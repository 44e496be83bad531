"""RDDL export (pyRDDLGym 2.x dialect): a domain file and an instance file for a POMDP.

What is written (``NAME_domain.rddl`` and ``NAME_instance.rddl`` beside it):

* one enumerated type and one ``state-fluent`` per state variable when every ``T[a]`` (and
  ``b0``) factors into independent per-variable rows; otherwise a single joint enum state
  fluent whose values are the flat states;
* one enum ``action-fluent`` with exactly ``|A|`` values (``max-nondef-actions = 1``);
* one enum ``observ-fluent`` per observation variable when ``O[a]`` factors likewise,
  else one joint observation fluent; it reads only *primed* state fluents, as ``O[a][s', o]``;
* the numbers as ``non-fluent`` tables in the instance file, e.g. ``TRANS_x(y, act, x)``
  over only the parents the table really depends on (found by
  :func:`compiler.export.factoring.drop_independent_axes`), and CPFs
  ``x' = Discrete(x_t, @v : TRANS_x(y, act, @v), ...)``;
* ``reward = REWARD(parents, act)``, ``discount`` and ``horizon`` in the instance.

RDDL's ``init-state`` is deterministic. A point ``b0`` becomes the fluents' defaults; any
other ``b0`` adds a ``started`` flag: the first step samples the state from ``b0`` (the
``INIT_*`` tables), pays no reward and emits an uninformative observation (the first value,
through the interm fluent ``first``, since an observ-fluent may not read an unprimed state
fluent). Values in the RDDL run are therefore shifted by one step (one factor of γ).

Names are mangled to RDDL identifiers by :data:`compiler.export.lexical.RDDL_NAMES`; enum
values must be unique across all types, so a value that another fluent already uses is
prefixed with its fluent's name (``obs_tiger_left``). :class:`RddlExport` keeps the maps.
Numbers are written without exponents (:func:`compiler.export.lexical.positional`).

Examples
--------
>>> import numpy as np
>>> from compiler.model import Model
>>> from compiler.space import FactoredSpace
>>> S = FactoredSpace.flat(["ok", "leaking"]); A = FactoredSpace.flat(["wait", "repair"], "act")
>>> Z = FactoredSpace.flat(["dry", "wet"], "sensor")
>>> m = Model(S, A, Z, [[[0.9, 0.1], [0, 1]], [[1, 0], [1, 0]]], [[[0.8, 0.2], [0.3, 0.7]]] * 2,
...           [[0, -5], [-10, -5]], b0=[0.8, 0.2], discount=0.95, name="valve")
>>> export = build(m)
>>> print(export.domain.splitlines()[1])
domain valve {
>>> [f.name for f in export.states], export.action.values, export.started
(['state'], ('wait', 'repair'), True)
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import scipy.sparse as sp

from ..atomic import atomic_text
from ..model import Model
from ..space import FactoredSpace
from .factoring import drop_independent_axes, factors, indicators, marginals
from .lexical import RDDL_NAMES, positional
from .preflight import normalised

#: Largest dense table (entries) built to look for independent parents; bigger joint tables
#: are written from the sparse matrices with every parent kept.
DENSE_LIMIT = 4_000_000
DEFAULT_HORIZON = 100
DOMAIN_SUFFIX = "_domain.rddl"
INSTANCE_SUFFIX = "_instance.rddl"


@dataclass(frozen=True)
class Fluent:
    """An enum-valued RDDL fluent: its identifier, its type and its values (without ``@``)."""

    name: str
    type_name: str
    values: tuple[str, ...]

    def value(self, index: int) -> str:
        """The ``@value`` literal of value ``index``."""
        return "@" + self.values[index]


@dataclass(frozen=True)
class RddlExport:
    """The two RDDL texts and the name maps needed to drive and read a pyRDDLGym run.

    Attributes
    ----------
    domain, instance : str
        File contents (domain; non-fluents + instance).
    states : tuple of Fluent
        State fluents, in the order of ``state_space``'s variables.
    state_space : FactoredSpace
        The model's state space, or its flat (joint) version when T does not factor; its
        flat index equals the model's state index either way.
    observations : tuple of Fluent
        Observation fluents, in the order of ``observation_space``'s variables.
    observation_space : FactoredSpace
        As ``state_space``, for observations.
    action : Fluent
        The action fluent; ``action.values[a]`` names model action ``a``.
    started : bool
        True if a ``started`` flag samples b0 on a first, reward-free step.
    """

    domain: str
    instance: str
    states: tuple[Fluent, ...]
    state_space: FactoredSpace
    observations: tuple[Fluent, ...]
    observation_space: FactoredSpace
    action: Fluent
    started: bool

    def action_dict(self, action: int) -> dict[str, str]:
        """The pyRDDLGym action for model action ``action`` (``{'act': 'listen'}``)."""
        return {self.action.name: self.action.values[action]}

    def state_index(self, state: Mapping[str, object]) -> int:
        """Model state index of a pyRDDLGym state dict (extra keys such as ``started`` ignored)."""
        return self._index(self.states, self.state_space, state)

    def observation_index(self, observation: Mapping[str, object]) -> int:
        """Model observation index of a pyRDDLGym observation dict."""
        return self._index(self.observations, self.observation_space, observation)

    @staticmethod
    def _index(
        fluents: Sequence[Fluent], space: FactoredSpace, values: Mapping[str, object]
    ) -> int:
        digits = [f.values.index(str(values[f.name]).lstrip("@")) for f in fluents]
        return int(space.encode(digits))


class _Names:
    """The one namespace of an export: pyRDDLGym cannot tell an object (enum value) from a
    pvariable of the same name, so identifiers and values must all differ."""

    def __init__(self) -> None:
        self.taken: set[str] = set()

    def identifier(self, name: str) -> str:
        return RDDL_NAMES.unique([name], self.taken)[0]

    def fluent(self, ident: str, values: Sequence[str]) -> Fluent:
        """The fluent ``ident`` (already reserved) with its type and values."""
        type_name = self.identifier(ident + "_t")
        legal = [RDDL_NAMES.legal(v) for v in values]
        # a value that is already a name gets its fluent's name in front
        prefixed = [f"{ident}_{v}" if v in self.taken else v for v in legal]
        return Fluent(ident, type_name, tuple(RDDL_NAMES.unique(prefixed, self.taken)))


def _variable_name(space: FactoredSpace, default: str) -> str:
    return space.variables[0].name if space.is_flat else default


def _fluent_names(
    names: _Names, space: FactoredSpace, factored: bool, joint: str
) -> list[tuple[str, Sequence[str]]]:
    """Reserve the fluent identifiers of a space; return them with their values."""
    if factored:
        return [(names.identifier(v.name), v.values) for v in space.variables]
    return [(names.identifier(_variable_name(space, joint)), space.names())]


def _joint(space: FactoredSpace, factored: bool, variable: str) -> FactoredSpace:
    if factored or space.is_flat:
        return space
    return FactoredSpace.numbered(space.size, "j", variable)


def _transitions_factor(model: Model) -> tuple[bool, list[list[np.ndarray]] | None]:
    """Whether T and b0 factor per state variable; the per-action marginals if so."""
    space = model.states
    if space.is_flat:
        return False, None
    onehots = indicators(space)
    per_action = []
    for t in model.T:
        margs = marginals(t, space, onehots)
        if not factors(t, space, margs):
            return False, None
        per_action.append(margs)
    b0 = sp.csr_matrix(model.b0.reshape(1, -1))
    if not factors(b0, space, marginals(b0, space, onehots)):
        return False, None
    return True, per_action


def _observations_factor(model: Model) -> tuple[bool, list[list[np.ndarray]] | None]:
    space = model.observations
    if space.is_flat:
        return False, None
    onehots = indicators(space)
    per_action = []
    for o in model.O:
        margs = marginals(o, space, onehots)
        if not factors(o, space, margs):
            return False, None
        per_action.append(margs)
    return True, per_action


class _Table:
    """A non-fluent table: name, parameter fluents and non-zero entries."""

    def __init__(self, name: str, params: list[Fluent], index: list[np.ndarray], values):
        self.name = name
        self.params = params
        self.index = index
        self.values = np.asarray(values, dtype=np.float64)

    def declaration(self) -> str:
        types = ", ".join(p.type_name for p in self.params)
        head = f"{self.name}({types})" if self.params else self.name
        return f"{head} : {{ non-fluent, real, default = 0.0 }};"

    def call(self, args: Sequence[str]) -> str:
        return f"{self.name}({', '.join(args)})" if args else self.name

    def entries(self) -> list[str]:
        columns = [
            [p.value(i) for i in range(len(p.values))] for p in self.params
        ]  # literal per value, looked up by index
        lines = []
        for k, value in enumerate(self.values.tolist()):
            args = [columns[j][int(self.index[j][k])] for j in range(len(self.params))]
            lines.append(f"    {self.call(args)} = {positional(value)};")
        return lines


def _dense_table(
    name: str, table: np.ndarray, parents: list[Fluent], child: Fluent | None
) -> tuple[_Table, list[int]]:
    """A table over ``parents`` (+ ``child``) with the independent parents dropped."""
    kept, reduced = drop_independent_axes(table, len(parents))
    params = [parents[i] for i in kept] + ([child] if child is not None else [])
    if reduced.ndim == 0:  # a constant: one parameterless entry (or none if zero)
        return _Table(name, [], [], [float(reduced)] if reduced else []), kept
    index = list(np.nonzero(reduced))
    return _Table(name, params, index, reduced[tuple(index)]), kept


def _sparse_table(
    name: str, mats: Sequence[sp.csr_matrix], state: Fluent, action: Fluent, child: Fluent
) -> _Table:
    """``name(state, act, child)`` from per-action sparse matrices (rows = joint states)."""
    rows, acts, cols, vals = [], [], [], []
    for a, m in enumerate(mats):
        coo = m.tocoo()
        rows.append(coo.row)
        acts.append(np.full(coo.nnz, a))
        cols.append(coo.col)
        vals.append(coo.data)
    index = [np.concatenate(rows), np.concatenate(acts), np.concatenate(cols)]
    return _Table(name, [state, action, child], index, np.concatenate(vals))


class _Cpf:
    """One conditional table turned into a ``Discrete`` CPF over a child fluent."""

    def __init__(self, table: _Table, kept: list[int], parents_args: list[str], child: Fluent):
        self.table = table
        self.args = [parents_args[i] for i in kept]
        self.child = child

    def discrete(self) -> str:
        cases = ", ".join(
            f"{self.child.value(i)} : {self.table.call([*self.args, self.child.value(i)])}"
            for i in range(len(self.child.values))
        )
        return f"Discrete({self.child.type_name}, {cases})"


def _conditional(
    name: str,
    per_action: Sequence[np.ndarray],
    row_space: FactoredSpace,
    parents: list[Fluent],
    args: list[str],
    child: Fluent,
) -> _Cpf:
    """CPF of ``child`` from per-action ``(|rows|, k)`` tables; parents = row fluents + act."""
    stacked = np.stack(per_action, axis=1)  # (rows, A, k)
    shaped = stacked.reshape(*row_space.sizes, len(per_action), stacked.shape[-1])
    table, kept = _dense_table(name, shaped, parents, child)
    return _Cpf(table, kept, args, child)


def _joint_conditional(
    name: str,
    mats: Sequence[sp.csr_matrix],
    row_space: FactoredSpace,
    parents: list[Fluent],
    args: list[str],
    state: Fluent,
    child: Fluent,
) -> _Cpf:
    """CPF of a joint ``child`` from sparse per-action matrices."""
    if row_space.size * len(mats) * len(child.values) <= DENSE_LIMIT:
        return _conditional(name, [m.toarray() for m in mats], row_space, parents, args, child)
    if len(parents) != 2:  # rows are a factored state: decode the flat rows into digits
        table = _sparse_table(name, mats, state, parents[-1], child)
        digits = row_space.decode(table.index[0])
        index = [digits[:, i] for i in range(digits.shape[1])] + table.index[1:]
        table = _Table(name, [*parents, child], index, table.values)
    else:
        table = _sparse_table(name, mats, parents[0], parents[1], child)
    return _Cpf(table, list(range(len(parents))), args, child)


def build(model: Model, *, horizon: int = DEFAULT_HORIZON) -> RddlExport:
    """Translate ``model`` into RDDL domain and instance texts.

    Parameters
    ----------
    model : Model
        A well-formed model (checked first).
    horizon : int
        The instance's ``horizon`` (pyRDDLGym truncates episodes there).

    Returns
    -------
    RddlExport

    Raises
    ------
    compiler.errors.ValidationError
        If a row of T or O is not a distribution.

    Examples
    --------
    >>> from compiler.space import FactoredSpace
    >>> S = FactoredSpace.flat(["l", "r"]); A = FactoredSpace.flat(["listen"], "act")
    >>> Z = FactoredSpace.flat(["hl", "hr"], "obs")
    >>> m = Model(S, A, Z, [np.eye(2)], [[[.85, .15], [.15, .85]]], [[-1], [-1]],
    ...           [1.0, 0.0], 0.95, name="t")
    >>> e = build(m, horizon=10)
    >>> "state = @l;" in e.instance, e.started
    (True, False)
    """
    model = normalised(model, "rddl")
    names = _Names()
    point = np.flatnonzero(model.b0 > 0)
    started = point.size != 1
    flag = names.identifier("started") if started else ""
    first = names.identifier("first") if started else ""

    state_factored, t_margs = _transitions_factor(model)
    obs_factored, o_margs = _observations_factor(model)
    state_space = _joint(model.states, state_factored, "state")
    obs_space = _joint(model.observations, obs_factored, "observation")
    # every fluent name first, so that no enum value can take one
    state_names = _fluent_names(names, model.states, state_factored, "state")
    obs_names = _fluent_names(names, model.observations, obs_factored, "observation")
    action_name = names.identifier(_variable_name(model.actions, "action"))
    states = [names.fluent(ident, values) for ident, values in state_names]
    observations = [names.fluent(ident, values) for ident, values in obs_names]
    action = names.fluent(action_name, model.actions.names())

    parents = [*states, action]
    now = [f.name for f in states] + [action.name]
    primed = [f.name + "'" for f in states] + [action.name]

    transition_cpfs: list[_Cpf] = []
    for i, fluent in enumerate(states):
        name = names.identifier(f"TRANS_{fluent.name}")
        if state_factored:
            assert t_margs is not None
            cpf = _conditional(name, [m[i] for m in t_margs], state_space, parents, now, fluent)
        else:
            cpf = _joint_conditional(name, model.T, state_space, parents, now, fluent, fluent)
        transition_cpfs.append(cpf)

    observation_cpfs: list[_Cpf] = []
    for j, fluent in enumerate(observations):
        name = names.identifier(f"OBS_{fluent.name}")
        if obs_factored:
            assert o_margs is not None
            cpf = _conditional(name, [m[j] for m in o_margs], state_space, parents, primed, fluent)
        else:
            cpf = _joint_conditional(name, model.O, state_space, parents, primed, states[0], fluent)
        observation_cpfs.append(cpf)

    reward_shaped = model.R.reshape(*state_space.sizes, model.num_actions)
    reward_table, reward_kept = _dense_table(
        names.identifier("REWARD"), reward_shaped, parents, None
    )
    reward_call = reward_table.call([now[i] for i in reward_kept])

    init_tables: list[_Table] = []
    if started:
        b0 = model.b0.reshape(state_space.sizes)
        for i, fluent in enumerate(states):
            axes = tuple(k for k in range(len(states)) if k != i)
            marginal = b0.sum(axis=axes) if axes else b0
            index = list(np.nonzero(marginal))
            init_tables.append(
                _Table(
                    names.identifier(f"INIT_{fluent.name}"), [fluent], index, marginal[tuple(index)]
                )
            )
    initial = state_space.decode(int(point[0])) if not started else np.zeros(len(states), int)

    tables = [c.table for c in transition_cpfs + observation_cpfs] + [reward_table] + init_tables
    domain_name = RDDL_NAMES.legal(model.name)

    out = [f"// {model.name}: exported by pomdpc from a {model.num_states}-state POMDP"]
    out.append(f"domain {domain_name} {{")
    out.append("  requirements = { partially-observed, multivalued };")
    out.append("  types {")
    for f in (*states, action, *observations):
        out.append(f"    {f.type_name} : {{{', '.join('@' + v for v in f.values)}}};")
    out.append("  };")
    out.append("  pvariables {")
    out += ["    " + t.declaration() for t in tables]
    if started:
        out.append(f"    {flag} : {{ state-fluent, bool, default = false }};")
        out.append(f"    {first} : {{ interm-fluent, bool }};")
    for f, digit in zip(states, initial, strict=True):
        out.append(f"    {f.name} : {{ state-fluent, {f.type_name}, default = {f.value(digit)} }};")
    out.append(
        f"    {action.name} : {{ action-fluent, {action.type_name}, default = {action.value(0)} }};"
    )
    for f in observations:
        out.append(f"    {f.name} : {{ observ-fluent, {f.type_name} }};")
    out.append("  };")
    out.append("  cpfs {")
    if started:
        out.append(f"    {first} = ~{flag};")
        out.append(f"    {flag}' = true;")
    for cpf, init in zip(transition_cpfs, init_tables or [None] * len(states), strict=True):
        dynamics = cpf.discrete()
        if init is not None:
            start = _Cpf(init, [], [], cpf.child).discrete()
            dynamics = f"if (~{flag}) then {start}\n      else {dynamics}"
        out.append(f"    {cpf.child.name}' = {dynamics};")
    for cpf in observation_cpfs:
        sensing = cpf.discrete()
        if started:
            sensing = f"if ({first}) then {cpf.child.value(0)}\n      else {sensing}"
        out.append(f"    {cpf.child.name} = {sensing};")
    out.append("  };")
    out.append(
        f"  reward = if ({flag}) then {reward_call} else 0.0;"
        if started
        else f"  reward = {reward_call};"
    )
    out.append("}")
    domain = "\n".join(out) + "\n"

    nf_name, inst_name = f"{domain_name}_nf", f"{domain_name}_inst"
    ins = [f"// {model.name}: parameters and instance (domain in {domain_name}{DOMAIN_SUFFIX})"]
    ins.append(f"non-fluents {nf_name} {{")
    ins.append(f"  domain = {domain_name};")
    ins.append("  non-fluents {")
    for t in tables:
        ins += t.entries()
    ins.append("  };")
    ins.append("}")
    ins.append(f"instance {inst_name} {{")
    ins.append(f"  domain = {domain_name};")
    ins.append(f"  non-fluents = {nf_name};")
    if not started:
        values = " ".join(f"{f.name} = {f.value(d)};" for f, d in zip(states, initial, strict=True))
        ins.append(f"  init-state {{ {values} }};")
    ins.append("  max-nondef-actions = 1;")
    ins.append(f"  horizon = {int(horizon)};")
    ins.append(f"  discount = {positional(model.discount)};")
    ins.append("}")
    instance = "\n".join(ins) + "\n"
    return RddlExport(
        domain,
        instance,
        tuple(states),
        state_space,
        tuple(observations),
        obs_space,
        action,
        started,
    )


def instance_path(domain_path: str | os.PathLike[str]) -> Path:
    """``OUT/NAME_instance.rddl`` for ``OUT/NAME_domain.rddl`` (else ``stem_instance.rddl``).

    Examples
    --------
    >>> instance_path("out/tiger_domain.rddl").name
    'tiger_instance.rddl'
    """
    path = Path(domain_path)
    stem = path.name[: -len(DOMAIN_SUFFIX)] if path.name.endswith(DOMAIN_SUFFIX) else path.stem
    return path.with_name(stem + INSTANCE_SUFFIX)


def write(
    model: Model, path: str | os.PathLike[str], *, horizon: int = DEFAULT_HORIZON
) -> RddlExport:
    """Write ``NAME_domain.rddl`` at ``path`` and ``NAME_instance.rddl`` beside it, atomically.

    Parameters
    ----------
    model : Model
        The model to export.
    path : path-like
        The domain file; the instance file's name is :func:`instance_path` of it.
    horizon : int
        The instance's horizon.

    Returns
    -------
    RddlExport
        The texts and name maps (useful to drive a pyRDDLGym environment).

    Examples
    --------
    >>> import tempfile
    >>> from compiler.space import FactoredSpace
    >>> S = FactoredSpace.flat(["l", "r"]); A = FactoredSpace.flat(["listen"], "act")
    >>> m = Model(S, A, FactoredSpace.flat(["z"], "obs"), [np.eye(2)], [np.ones((2, 1))],
    ...           [[0.0], [0.0]], [0.5, 0.5], 0.9, name="t")
    >>> out = Path(tempfile.mkdtemp()) / "t_domain.rddl"
    >>> _ = write(m, out)
    >>> sorted(p.name for p in out.parent.iterdir())
    ['t_domain.rddl', 't_instance.rddl']
    """
    export = build(model, horizon=horizon)
    with atomic_text(path) as handle:
        handle.write(export.domain)
    with atomic_text(instance_path(path)) as handle:
        handle.write(export.instance)
    return export
