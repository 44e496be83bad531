"""The lower tier: compile T, O and R from a list of parameterised matrix functions (ops).

Seed 002 (IV.F) addresses every lower-tier call as ``function(table, k, m, n)``: a function
applied to an entry, a row, a column or a whole matrix of ``T``, ``O`` or ``R``, with
wildcards. Here one call is an :class:`Op`; ``actions``, ``rows`` and ``cols`` are
:meth:`FactoredSpace.select <compiler.ir.space.FactoredSpace.select>` patterns (``"*"``,
``"LabRegC|*|Facing"``, ``{"navigation": "LabRegC"}``), so one op can address the states of a
factored pattern across every value of the other variables (modalities). The functions are
documented in :mod:`compiler.lower.functions` and docs/lower-tier.md.

Superimposition rule (how ops combine; tested in tests/compiler/lower/test_superimposition.py)
-----------------------------------------------------------------------------------------------
1. **Start.** Before any op, every action's ``T[a]`` is the identity: the *frame axiom*,
   every variable keeps its value unless an op says otherwise. Every ``O[a]`` is empty
   (all zero) and ``R`` is zero.
2. **Order.** Ops apply one at a time, in list order (file order for a scenario); an op
   applied to a pattern of actions applies to each selected action in turn. Each op reads
   the matrix as the earlier ops left it and changes only entries in its footprint
   ``actions x rows x cols``.
3. **How each function combines with what is there:**
   ``set`` overwrites (later wins); ``add`` adds; ``scale`` and ``multiply`` multiply stored
   entries (absent entries are 0 and stay 0); ``normalize`` divides each row by its sum;
   ``frame``, ``product`` and ``similarity`` replace whole rows; ``effect``, ``gaussian``
   and ``interpolate`` redistribute the mass already in each row (row sums are kept), so
   independent stochastic effects superimpose by composition in file order.
4. **Nothing is implicit.** No row is normalised unless a ``normalize`` op (or the
   per-modality normalisation inside ``similarity``) says so; :mod:`compiler.ir.validate`
   reports rows that are not distributions, naming the ops that wrote them
   (:func:`trace_entry`).
5. **Rewards.** With ``sense="cost"`` the R ops write costs and the model stores
   ``R = -cost`` (the :class:`~compiler.ir.model.Model` convention).

Modules, in the order one op parameter travels from YAML to the CSR arrays:
:mod:`~compiler.lower.op` (:class:`Op`, the function signatures and :func:`check_op`, the one
check of an op, parsing its ``effect``), :mod:`~compiler.lower.engine` (ops applied in order),
:mod:`~compiler.lower.call` (the context a function runs in: selected rows and columns, scalar
parameters and value blocks), :mod:`~compiler.lower.functions` (the registry) with
:mod:`~compiler.lower.entries`, :mod:`~compiler.lower.rows` and :mod:`~compiler.lower.mass`
(what each function does), :mod:`~compiler.lower.effects` (effects applied to indices,
per-variable matrices and their row-wise product), :mod:`~compiler.lower.table` (the sparse
matrices being built), :mod:`~compiler.lower.trace` (tracing); import the entry points from
:mod:`compiler.lower`.

Provenance: every op leaves one JSON-ready record in ``Model.provenance`` (its fields,
source ``FILE:LINE:COL``, upper-tier origin, the action names it applied to and the number
of entries it wrote); :func:`trace_entry` replays the ops on a single row to list exactly
which ops wrote a given entry and the value each left.

Examples
--------
>>> from compiler.ir.space import FactoredSpace, Variable
>>> S = FactoredSpace([Variable("nav", ("Region1", "Region2")),
...                    Variable("human", ("Facing", "Greeted"))])
>>> A = FactoredSpace.flat(["idle", "greet"], "action")
>>> Z = FactoredSpace([Variable("human", ("Facing", "Greeted"))])
>>> ops = [Op("effect", "T", "greet", {"human": "Facing"},
...           params={"effect": {"human": "Greeted"}, "probability": 0.8}),
...        Op("similarity", "O", params={"metrics": {"human": [[9, 1], [1, 9]]}}),
...        Op("set", "R", "greet", params={"value": -1.0})]
>>> m = compile_ops(S, A, Z, ops, b0="*", discount=0.95, name="greeting")
>>> round(float(m.T[1][S.index("Region2|Facing"), S.index("Region2|Greeted")]), 3)
0.8
>>> [step.value_after for step in trace_entry(m, "T", "greet", "Region2|Facing",
...                                           "Region2|Greeted")]
[0.8]
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

from compiler.errors import ScenarioError, did_you_mean
from compiler.ir.model import Model, Sense
from compiler.ir.space import FactoredSpace, PatternError
from compiler.lower.engine import Engine, LowerResult, Watcher
from compiler.lower.functions import FUNCTIONS
from compiler.lower.op import TABLES, Op
from compiler.lower.trace import TraceStep, format_trace, trace_entry

__all__ = [
    "FUNCTIONS",
    "TABLES",
    "LowerResult",
    "Op",
    "TraceStep",
    "Watcher",
    "apply_ops",
    "compile_ops",
    "format_trace",
    "initial_belief",
    "trace_entry",
]


def apply_ops(
    states: FactoredSpace,
    ops: Sequence[Op],
    *,
    actions: FactoredSpace | None = None,
    observations: FactoredSpace | None = None,
) -> LowerResult:
    """Run ``ops`` and return the raw matrices (no belief, discount or validation).

    Parameters
    ----------
    states : FactoredSpace
    ops : sequence of Op
    actions : FactoredSpace, optional
        Default: one action named ``act``.
    observations : FactoredSpace, optional
        Default: one observation named ``none``.

    Returns
    -------
    LowerResult
        ``T``, ``O`` (CSR per action), ``R`` and the provenance records; ``R_parts``, R per
        reward category, when some op on R names a category (:attr:`Op.category`).

    Raises
    ------
    ScenarioError
        For an unknown function, table, parameter, variable or value, located at the op.

    Examples
    --------
    >>> S = FactoredSpace.flat(["a", "b"])
    >>> apply_ops(S, [Op("set", "T", rows="a", cols="*", params={"value": 0.5})]).T[0].toarray()
    array([[0.5, 0.5],
           [0. , 1. ]])
    >>> ops = [Op("add", "R", params={"value": -1.0}),
    ...        Op("add", "R", rows="b", params={"value": 10.0, "category": "goal"})]
    >>> {c: part[:, 0].tolist() for c, part in apply_ops(S, ops).R_parts.items()}
    {'goal': [0.0, 10.0], 'other': [-1.0, -1.0]}
    """
    engine = Engine(
        states,
        actions or FactoredSpace.flat(["act"], "action"),
        observations or FactoredSpace.flat(["none"], "observation"),
        categories=any(op.table == "R" and op.category is not None for op in ops),
    )
    records = [engine.apply(op, i) for i, op in enumerate(ops)]
    result = engine.result()
    result.provenance = records
    return result


def initial_belief(states: FactoredSpace, spec: Any) -> np.ndarray:
    """Read an initial belief: an array over states, a pattern, or per-variable marginals.

    Parameters
    ----------
    states : FactoredSpace
    spec : array_like, Pattern, list of names or mapping
        A length-``|S|`` array of probabilities; a pattern (``"*"``, ``"Hall|*"``,
        ``{"door": "open"}``) or a list of state names: uniform over the states selected;
        or ``{variable: {value: p}}`` (every value a mapping): independent marginals,
        unlisted variables uniform.

    Returns
    -------
    numpy.ndarray, shape (|S|,)

    Examples
    --------
    >>> S = FactoredSpace.flat(["a", "b", "c"])
    >>> initial_belief(S, "a,b").tolist()
    [0.5, 0.5, 0.0]
    >>> initial_belief(S, {"state": {"c": 1.0}}).tolist()
    [0.0, 0.0, 1.0]
    >>> initial_belief(S, [1, 0, 0]).tolist(), initial_belief(S, ["c", "a"]).tolist()
    ([1.0, 0.0, 0.0], [0.5, 0.0, 0.5])
    """
    if isinstance(spec, Mapping) and spec and all(isinstance(v, Mapping) for v in spec.values()):
        belief = np.ones(1)
        for variable in states.variables:
            marginal = np.full(variable.size, 1.0 / variable.size)
            if variable.name in spec:
                marginal = np.zeros(variable.size)
                for value, p in spec[variable.name].items():
                    marginal[variable.index(value)] = float(p)
            belief = np.outer(belief, marginal).ravel()
        unknown = set(spec) - {v.name for v in states.variables}
        if unknown:
            name = sorted(unknown)[0]
            raise PatternError(
                f"unknown variable '{name}'", did_you_mean(name, [v.name for v in states.variables])
            )
        return belief
    if isinstance(spec, Sequence | np.ndarray) and not isinstance(spec, str):
        if len(spec) and all(isinstance(x, str) for x in spec):  # state names
            selected = np.unique([states.index(name) for name in spec])
            belief = np.zeros(states.size)
            belief[selected] = 1.0 / selected.size
            return belief
        # numbers are always probabilities (never flat indices: [1, 0] means "state 0")
        belief = np.asarray(spec, dtype=np.float64).ravel()
        if belief.size != states.size:
            raise ValueError(f"{belief.size} probabilities given for {states.size} states")
        return belief
    selected = states.select(spec)
    belief = np.zeros(states.size)
    belief[selected] = 1.0 / selected.size
    return belief


def compile_ops(
    states: FactoredSpace,
    actions: FactoredSpace,
    observations: FactoredSpace,
    ops: Sequence[Op],
    *,
    b0: Any,
    discount: float,
    labels: Mapping[str, Any] | None = None,
    name: str = "model",
    sense: Sense = "reward",
    metadata: Mapping[str, Any] | None = None,
) -> Model:
    """Compile a :class:`~compiler.ir.model.Model` from lower-tier ops (see module docstring).

    Parameters
    ----------
    states, actions, observations : FactoredSpace
        The model's spaces.
    ops : sequence of Op
        Applied in order (the superimposition rule in the module docstring).
    b0 : array_like, Pattern or mapping
        Initial belief, read by :func:`initial_belief`.
    discount : float
    labels : mapping str -> Pattern or bool mask, optional
        Atomic propositions over states.
    name : str
    sense : {"reward", "cost"}
        ``"cost"``: R ops wrote costs; the model stores ``R = -cost``.
    metadata : mapping, optional
        Copied into ``Model.metadata`` (H-scenario sets ``"scenario"`` to the source path).

    Returns
    -------
    Model
        With one provenance record per op: the op's fields, ``where`` (``FILE:LINE:COL``),
        ``applied_to`` (action names), ``entries`` (number of entries written); with
        ``reward_parts`` (R per category, summing to R) when some R op names a category,
        the R ops that name none making up :data:`~compiler.ir.model.DEFAULT_REWARD_CATEGORY`.

    Raises
    ------
    ScenarioError
        For a malformed op (located at ``op.source``). Non-stochastic rows are *not* an
        error here; :func:`compiler.ir.validate.check_model` reports them.

    Examples
    --------
    >>> S = FactoredSpace.flat(["left", "right"])
    >>> A = FactoredSpace.flat(["listen"], "action")
    >>> Z = FactoredSpace.flat(["hear-left", "hear-right"], "observation")
    >>> ops = [Op("set", "O", params={"values": [[0.85, 0.15], [0.15, 0.85]]}),
    ...        Op("set", "R", params={"value": -1})]
    >>> m = compile_ops(S, A, Z, ops, b0="*", discount=0.95)
    >>> m.O[0].toarray().tolist(), m.R.ravel().tolist(), m.b0.tolist()
    ([[0.85, 0.15], [0.15, 0.85]], [-1.0, -1.0], [0.5, 0.5])
    """
    result = apply_ops(states, ops, actions=actions, observations=observations)
    belief = _read("initial belief", lambda: initial_belief(states, b0))
    masks = {}
    for key, value in (labels or {}).items():
        if _is_mask(value, states):
            masks[key] = np.asarray(value, dtype=bool)
        else:
            masks[key] = _read(f"label '{key}'", functools.partial(states.mask, value))
    return Model(
        states=states,
        actions=actions,
        observations=observations,
        T=result.T,
        O=result.O,
        R=-result.R if sense == "cost" else result.R,
        b0=belief,
        discount=discount,
        sense=sense,
        labels=masks,
        name=name,
        provenance=result.provenance,
        metadata=dict(metadata or {}),
        reward_parts=None
        if result.R_parts is None
        else {c: -part if sense == "cost" else part for c, part in result.R_parts.items()},
    )


def _read(what: str, read: Callable[[], Any]) -> Any:
    """``read()``, with pattern and value mistakes reported as ScenarioErrors about ``what``."""
    try:
        return read()
    except PatternError as exc:
        raise ScenarioError(f"{what}: {exc.message}", None, exc.hint or None) from None
    except ValueError as exc:
        raise ScenarioError(f"{what}: {exc}") from None


def _is_mask(value: Any, states: FactoredSpace) -> bool:
    array = np.asarray(value) if not isinstance(value, str | Mapping) else None
    return array is not None and array.dtype == bool and array.size == states.size
