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
  :func:`compiler.formats.factoring.drop_independent_axes`), and CPFs
  ``x' = Discrete(x_t, @v : TRANS_x(y, act, @v), ...)``; a joint table is written either so
  (dense, ``|S| |A| |S|`` ground entries) or, when cheaper for pyRDDLGym, by the non-zeros of
  each row (sparse, ``2 K |S| |A|``): the encodings and the cost model that picks one are in
  :mod:`compiler.formats.rddl.sparse`; each table's most frequent value is its default;
* ``reward = REWARD(parents, act)``, ``discount`` and ``horizon`` in the instance.

RDDL's ``init-state`` is deterministic. A point ``b0`` becomes the fluents' defaults; any
other ``b0`` adds a ``started`` flag: the first step samples the state from ``b0`` (the
``INIT_*`` tables), pays no reward and emits an uninformative observation (the first value,
through the interm fluent ``first``, since an observ-fluent may not read an unprimed state
fluent). Values in the RDDL run are therefore shifted by one step (one factor of γ).

Names are mangled to RDDL identifiers by :data:`compiler.formats.lexical.RDDL_NAMES`; enum
values must be unique across all types, so a value that another fluent already uses is
prefixed with its fluent's name (``obs_tiger_left``). :class:`RddlExport` keeps the maps.
Numbers are written without exponents (:func:`compiler.formats.lexical.positional`).

Examples
--------
>>> from compiler.ir.examples import valve
>>> m = valve()
>>> export = build(m)
>>> print(export.domain.splitlines()[1])
domain valve {
>>> [f.name for f in export.states], export.action.values, export.started
(['state'], ('wait', 'repair'), True)
>>> export.encodings
{'state': 'dense', 'sensor': 'dense'}
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import scipy.sparse as sp

from compiler.atomic import atomic_text
from compiler.formats.factoring import factors, indicators, marginals
from compiler.formats.lexical import RDDL_NAMES, positional
from compiler.formats.preflight import normalised
from compiler.formats.rddl.sparse import ENCODINGS, SparseCpf, joint_cpf
from compiler.formats.rddl.tables import Cpf, Fluent, Names, Table, conditional, dense_table
from compiler.ir.model import Model
from compiler.ir.space import FactoredSpace

DEFAULT_HORIZON = 100
DOMAIN_SUFFIX = "_domain.rddl"
INSTANCE_SUFFIX = "_instance.rddl"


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
    encodings : dict of str to str
        Per CPF child (fluent name): ``'factored'`` (per-variable table), ``'dense'`` or
        ``'sparse'`` (joint table, see :mod:`compiler.formats.rddl.sparse`).
    ground_entries : int
        Ground non-fluent entries pyRDDLGym builds for all tables (its compile cost).
    written_entries : int
        Non-fluent entries written to the instance (its parse cost).
    """

    domain: str
    instance: str
    states: tuple[Fluent, ...]
    state_space: FactoredSpace
    observations: tuple[Fluent, ...]
    observation_space: FactoredSpace
    action: Fluent
    started: bool
    encodings: dict[str, str]
    ground_entries: int
    written_entries: int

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


def _variable_name(space: FactoredSpace, default: str) -> str:
    return space.variables[0].name if space.is_flat else default


def _fluent_names(
    names: Names, space: FactoredSpace, factored: bool, joint: str
) -> list[tuple[str, Sequence[str]]]:
    """Reserve the fluent identifiers of a space; return them with their values."""
    if factored:
        return [(names.identifier(v.name), v.values) for v in space.variables]
    return [(names.identifier(_variable_name(space, joint)), space.names())]


def _joint(space: FactoredSpace, factored: bool, variable: str) -> FactoredSpace:
    if factored or space.is_flat:
        return space
    return FactoredSpace.numbered(space.size, "j", variable)


def _per_variable(
    mats: Sequence[sp.spmatrix], space: FactoredSpace
) -> list[list[np.ndarray]] | None:
    """Per matrix, the per-variable marginals of its rows if every row is their product.

    ``None`` when the space is flat (nothing to factor) or some row does not factor.
    """
    if space.is_flat:
        return None
    onehots = indicators(space)
    per_matrix = []
    for matrix in mats:
        margs = marginals(matrix, space, onehots)
        if not factors(matrix, space, margs):
            return None
        per_matrix.append(margs)
    return per_matrix


def build(model: Model, *, horizon: int = DEFAULT_HORIZON, encoding: str = "auto") -> RddlExport:
    """Translate ``model`` into RDDL domain and instance texts.

    Parameters
    ----------
    model : Model
        A well-formed model (checked first).
    horizon : int
        The instance's ``horizon`` (pyRDDLGym truncates episodes there).
    encoding : {'auto', 'dense', 'sparse'}
        How joint (unfactorable) transition and observation tables are written;
        ``'auto'`` picks the cheaper per table (:func:`compiler.formats.rddl.sparse.choose`).
        Per-variable tables of a factored model are always dense.

    Returns
    -------
    RddlExport

    Raises
    ------
    compiler.errors.ValidationError
        If a row of T or O is not a distribution.
    ValueError
        If ``encoding`` is not one of the three.

    Examples
    --------
    >>> from compiler.ir.space import FactoredSpace
    >>> S = FactoredSpace.flat(["l", "r"]); A = FactoredSpace.flat(["listen"], "act")
    >>> Z = FactoredSpace.flat(["hl", "hr"], "obs")
    >>> m = Model(S, A, Z, [np.eye(2)], [[[.85, .15], [.15, .85]]], [[-1], [-1]],
    ...           [1.0, 0.0], 0.95, name="t")
    >>> e = build(m, horizon=10)
    >>> "state = @l;" in e.instance, e.started
    (True, False)
    """
    if encoding not in ENCODINGS:
        raise ValueError(f"encoding must be one of {ENCODINGS}, got {encoding!r}")
    model = normalised(model, "rddl")
    names = Names()
    point = np.flatnonzero(model.b0 > 0)
    started = point.size != 1
    flag = names.identifier("started") if started else ""
    first = names.identifier("first") if started else ""

    b0_row = sp.csr_matrix(model.b0.reshape(1, -1))
    t_margs = _per_variable(model.T, model.states)
    if _per_variable([b0_row], model.states) is None:
        t_margs = None  # per-variable INIT tables would lose b0's correlations
    o_margs = _per_variable(model.O, model.observations)
    state_factored, obs_factored = t_margs is not None, o_margs is not None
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

    encodings: dict[str, str] = {}

    def cpfs(prefix, fluents, marginals, tables, reads) -> list[Cpf | SparseCpf]:
        """One CPF per fluent: per-variable tables where they factor, else the joint."""
        out: list[Cpf | SparseCpf] = []
        for i, fluent in enumerate(fluents):
            name = names.identifier(f"{prefix}_{fluent.name}")
            if marginals is not None:
                rows = [m[i] for m in marginals]
                out.append(conditional(name, rows, state_space, parents, reads, fluent))
                encodings[fluent.name] = "factored"
            else:
                out.append(
                    joint_cpf(
                        name,
                        tables,
                        state_space,
                        parents,
                        reads,
                        fluent,
                        names,
                        encoding,
                    )
                )
                encodings[fluent.name] = out[-1].encoding
        return out

    transition_cpfs = cpfs("TRANS", states, t_margs, model.T, now)
    observation_cpfs = cpfs("OBS", observations, o_margs, model.O, primed)

    reward_shaped = model.R.reshape(*state_space.sizes, model.num_actions)
    reward_table, reward_kept = dense_table(
        names.identifier("REWARD"), reward_shaped, parents, None
    )

    init_tables: list[Table] = []
    if started:
        b0 = model.b0.reshape(state_space.sizes)
        for i, fluent in enumerate(states):
            axes = tuple(k for k in range(len(states)) if k != i)
            marginal = b0.sum(axis=axes) if axes else b0
            index = list(np.nonzero(marginal))
            init_tables.append(
                Table(
                    names.identifier(f"INIT_{fluent.name}"), [fluent], index, marginal[tuple(index)]
                )
            )
    initial = state_space.decode(int(point[0])) if not started else np.zeros(len(states), int)

    pieces = _Pieces(
        name=RDDL_NAMES.legal(model.name),
        comment=f"{model.name}: exported by pomdpc from a {model.num_states}-state POMDP",
        states=states,
        action=action,
        observations=observations,
        transitions=transition_cpfs,
        sensing=observation_cpfs,
        reward=reward_table,
        reward_call=reward_table.call([now[i] for i in reward_kept]),
        inits=init_tables,
        flag=flag,
        first=first,
        initial=[int(d) for d in initial],
        horizon=int(horizon),
        discount=model.discount,
    )
    return RddlExport(
        _domain_text(pieces),
        _instance_text(pieces),
        tuple(states),
        state_space,
        tuple(observations),
        obs_space,
        action,
        started,
        encodings,
        sum(t.groundings for t in pieces.tables),
        sum(len(t.values) for t in pieces.tables),
    )


@dataclass
class _Pieces:
    """Everything the two RDDL texts are assembled from."""

    name: str
    comment: str
    states: list[Fluent]
    action: Fluent
    observations: list[Fluent]
    transitions: list[Cpf | SparseCpf]
    sensing: list[Cpf | SparseCpf]
    reward: Table
    reward_call: str
    inits: list[Table]  # empty for a point b0
    flag: str  # the 'started' fluent, "" for a point b0
    first: str  # the interm fluent 'first', "" for a point b0
    initial: list[int]  # default value index of each state fluent
    horizon: int
    discount: float

    @property
    def tables(self) -> list[Table]:
        cpf_tables = [t for c in self.transitions + self.sensing for t in c.tables]
        return cpf_tables + [self.reward, *self.inits]

    @property
    def slot_types(self) -> list[Fluent]:
        return [t for c in self.transitions + self.sensing for t in c.types]


def _domain_text(p: _Pieces) -> str:
    out = [f"// {p.comment}", f"domain {p.name} {{"]
    out.append("  requirements = { partially-observed, multivalued };")
    out.append("  types {")
    for f in (*p.states, p.action, *p.observations, *p.slot_types):
        out.append(f"    {f.type_name} : {{{', '.join('@' + v for v in f.values)}}};")
    out.append("  };")
    out.append("  pvariables {")
    out += ["    " + t.declaration() for t in p.tables]
    if p.flag:
        out.append(f"    {p.flag} : {{ state-fluent, bool, default = false }};")
        out.append(f"    {p.first} : {{ interm-fluent, bool }};")
    for f, digit in zip(p.states, p.initial, strict=True):
        out.append(f"    {f.name} : {{ state-fluent, {f.type_name}, default = {f.value(digit)} }};")
    act = p.action
    out.append(f"    {act.name} : {{ action-fluent, {act.type_name}, default = {act.value(0)} }};")
    out += [f"    {f.name} : {{ observ-fluent, {f.type_name} }};" for f in p.observations]
    out.append("  };")
    out.append("  cpfs {")
    if p.flag:
        out += [f"    {p.first} = ~{p.flag};", f"    {p.flag}' = true;"]
    inits: list[Table | None] = [*p.inits] or [None] * len(p.states)
    for cpf, init in zip(p.transitions, inits, strict=True):
        dynamics = cpf.expression()
        if init is not None:
            start = Cpf(init, [], [], cpf.child).discrete()
            dynamics = f"if (~{p.flag}) then {start}\n      else {dynamics}"
        out.append(f"    {cpf.child.name}' = {dynamics};")
    for cpf in p.sensing:
        sensing = cpf.expression()
        if p.flag:
            sensing = f"if ({p.first}) then {cpf.child.value(0)}\n      else {sensing}"
        out.append(f"    {cpf.child.name} = {sensing};")
    out.append("  };")
    reward = f"if ({p.flag}) then {p.reward_call} else 0.0" if p.flag else p.reward_call
    out += [f"  reward = {reward};", "}"]
    return "\n".join(out) + "\n"


def _instance_text(p: _Pieces) -> str:
    nf_name = f"{p.name}_nf"
    out = [f"// {p.comment}; the domain is in {p.name}{DOMAIN_SUFFIX}"]
    out += [f"non-fluents {nf_name} {{", f"  domain = {p.name};", "  non-fluents {"]
    for t in p.tables:
        out += t.entries()
    out += ["  };", "}", f"instance {p.name}_inst {{", f"  domain = {p.name};"]
    out.append(f"  non-fluents = {nf_name};")
    if not p.flag:
        pairs = zip(p.states, p.initial, strict=True)
        out.append(f"  init-state {{ {' '.join(f'{f.name} = {f.value(d)};' for f, d in pairs)} }};")
    out.append("  max-nondef-actions = 1;")
    out.append(f"  horizon = {p.horizon};")
    out.append(f"  discount = {positional(p.discount)};")
    out.append("}")
    return "\n".join(out) + "\n"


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
    model: Model,
    path: str | os.PathLike[str],
    *,
    horizon: int = DEFAULT_HORIZON,
    encoding: str = "auto",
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
    encoding : {'auto', 'dense', 'sparse'}
        As in :func:`build`.

    Returns
    -------
    RddlExport
        The texts and name maps (useful to drive a pyRDDLGym environment).

    Examples
    --------
    >>> import tempfile
    >>> from compiler.ir.space import FactoredSpace
    >>> S = FactoredSpace.flat(["l", "r"]); A = FactoredSpace.flat(["listen"], "act")
    >>> m = Model(S, A, FactoredSpace.flat(["z"], "obs"), [np.eye(2)], [np.ones((2, 1))],
    ...           [[0.0], [0.0]], [0.5, 0.5], 0.9, name="t")
    >>> out = Path(tempfile.mkdtemp()) / "t_domain.rddl"
    >>> _ = write(m, out)
    >>> sorted(p.name for p in out.parent.iterdir())
    ['t_domain.rddl', 't_instance.rddl']
    """
    export = build(model, horizon=horizon, encoding=encoding)
    with atomic_text(path) as handle:
        handle.write(export.domain)
    with atomic_text(instance_path(path)) as handle:
        handle.write(export.instance)
    return export
