"""The lower tier: compile T, O and R from a list of parameterised matrix functions (ops).

Seed 002 (IV.F) addresses every lower-tier call as ``function(table, k, m, n)``: a function
applied to an entry, a row, a column or a whole matrix of ``T``, ``O`` or ``R``, with
wildcards. Here one call is an :class:`Op`; ``actions``, ``rows`` and ``cols`` are
:meth:`FactoredSpace.select <compiler.space.FactoredSpace.select>` patterns (``"*"``,
``"LabRegC|*|Facing"``, ``{"navigation": "LabRegC"}``), so one op can address the states of a
factored pattern across every value of the other variables (modalities). The functions are
documented in :mod:`compiler.lower_functions` and docs/lower-tier.md.

Superimposition rule (how ops combine; tested in tests/compiler/test_lower_superimposition.py)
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
   per-modality normalisation inside ``similarity``) says so; :mod:`compiler.validate`
   reports rows that are not distributions, naming the ops that wrote them
   (:func:`trace_entry`).
5. **Rewards.** With ``sense="cost"`` the R ops write costs and the model stores
   ``R = -cost`` (the :class:`~compiler.model.Model` convention).

Provenance: every op leaves one JSON-ready record in ``Model.provenance`` (its fields,
source ``FILE:LINE:COL``, upper-tier origin, the action names it applied to and the number
of entries it wrote); :func:`trace_entry` replays the ops on a single row to list exactly
which ops wrote a given entry and the value each left.

Examples
--------
>>> from compiler.space import FactoredSpace, Variable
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

import json
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .errors import Location, ScenarioError, did_you_mean
from .lower_call import OpCall, op_error
from .lower_functions import FUNCTIONS
from .lower_table import SparseTable
from .model import Model, Sense
from .space import FactoredSpace, Pattern, PatternError

TABLES = ("T", "O", "R")


@dataclass(frozen=True)
class Op:
    """One lower-tier call: ``function(table, k, m, n)`` of seed 002 IV.F.

    Parameters
    ----------
    function : str
        One of :data:`compiler.lower_functions.FUNCTIONS`: ``set``, ``add``, ``scale``,
        ``multiply``, ``normalize``, ``frame``, ``product``, ``similarity``, ``effect``,
        ``gaussian``, ``interpolate``.
    table : {"T", "O", "R"}
        The model table edited.
    actions : Pattern
        Action pattern over the action space (``"*"`` = every action).
    rows : Pattern
        ``T``: from-state pattern; ``O``: end-state pattern; ``R``: state pattern.
    cols : Pattern
        ``T``: to-state pattern; ``O``: observation pattern; ``R``: must be ``"*"``.
        Effects relative to the from-state ("apply across the other modalities") are not
        written here but as ``params["effect"] = {variable: value}``: the end state of
        from-state ``s`` is ``s`` with those variables replaced, the other variables kept
        (frame axiom). ``cols`` then filters the resulting end states.
    params : mapping
        The function's parameters, e.g. ``{"value": 0.8}``, ``{"factor": 0.5}``,
        ``{"effect": {"dialog": "Greeted"}, "value": 0.8}``.
    source : Location, optional
        The scenario ``FILE:LINE:COL`` that produced the op (errors point there).
    origin : mapping
        Upper-tier provenance (rule, instance, the ancestor that supplied each parameter);
        empty for ops written directly in YAML.

    Examples
    --------
    >>> op = Op("set", "T", actions="greet", rows={"dialog": "Facing"},
    ...         params={"effect": {"dialog": "Greeted"}, "value": 0.8})
    >>> op.table, op.cols
    ('T', '*')
    """

    function: str
    table: str
    actions: Pattern = "*"
    rows: Pattern = "*"
    cols: Pattern = "*"
    params: Mapping[str, Any] = field(default_factory=dict)
    source: Location | None = None
    origin: Mapping[str, Any] = field(default_factory=dict)

    def __hash__(self) -> int:
        # params and patterns may be dicts: hash the canonical JSON form instead
        return hash(json.dumps(self.to_json(), sort_keys=True, default=str))

    def to_json(self) -> dict[str, Any]:
        """The op as a JSON-ready dict (patterns and parameters as plain lists/dicts)."""
        return {
            "function": self.function,
            "table": self.table,
            "actions": _jsonable(self.actions),
            "rows": _jsonable(self.rows),
            "cols": _jsonable(self.cols),
            "params": _jsonable(self.params),
            "source": None
            if self.source is None
            else {
                "file": self.source.file,
                "line": self.source.line,
                "column": self.source.column,
            },
            "origin": _jsonable(self.origin),
        }

    @classmethod
    def from_json(cls, data: Mapping[str, Any]) -> Op:
        """Inverse of :meth:`to_json` (also reads a provenance record)."""
        source = data.get("source")
        return cls(
            function=data["function"],
            table=data["table"],
            actions=data.get("actions", "*"),
            rows=data.get("rows", "*"),
            cols=data.get("cols", "*"),
            params=data.get("params", {}),
            source=None
            if source is None
            else Location(source["file"], source.get("line", 0), source.get("column", 0)),
            origin=data.get("origin", {}),
        )


def _jsonable(value: Any) -> Any:
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, Mapping):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_jsonable(v) for v in value]
    return value


@dataclass
class LowerResult:
    """The matrices the ops produced, before they are wrapped into a :class:`Model`.

    Attributes
    ----------
    T, O : list of scipy.sparse.csr_matrix
        Per action, ``(|S|, |S|)`` and ``(|S|, |O|)``.
    R : numpy.ndarray
        ``(|S|, |A|)`` as the ops wrote it (costs when the model's sense is "cost").
    provenance : list of dict
        One record per op (see :func:`compile_ops`).
    """

    T: list[Any]
    O: list[Any]
    R: np.ndarray
    provenance: list[dict[str, Any]]


#: ``watch(op_index, table, action, written_keys, store)`` called after each op/action.
Watcher = Callable[[int, str, int, np.ndarray, SparseTable], None]


class _Engine:
    """Applies ops in order to per-(table, action) sparse tables."""

    def __init__(
        self,
        states: FactoredSpace,
        actions: FactoredSpace,
        observations: FactoredSpace,
        row_filter: np.ndarray | None = None,
        watch: Watcher | None = None,
    ):
        self.states, self.actions, self.observations = states, actions, observations
        self.row_filter = row_filter
        self.watch = watch
        self.tables: dict[tuple[str, int], SparseTable] = {}

    def table(self, name: str, action: int) -> SparseTable:
        key = (name, action)
        if key not in self.tables:
            n = self.states.size
            if name == "T":
                self.tables[key] = SparseTable.identity(n)
            else:
                self.tables[key] = SparseTable(n, self.observations.size if name == "O" else 1)
        return self.tables[key]

    def apply(self, op: Op, index: int) -> dict[str, Any]:
        _check_op(op, index)
        action_ids = self._select(self.actions, op.actions, op, index, "actions")
        rows = self._select(self.states, op.rows, op, index, "rows")
        selected, subset = rows.size, None
        if self.row_filter is not None:
            rows, subset, _ = np.intersect1d(
                rows, self.row_filter, assume_unique=True, return_indices=True
            )
        written = 0
        shared: dict[str, Any] = {}
        for a in action_ids.tolist():
            call = OpCall(
                op=op,
                index=index,
                table=op.table,
                action=a,
                rows=rows,
                store=self.table(op.table, a),
                states=self.states,
                observations=self.observations,
                action_space=self.actions,
                other_table=lambda b, name=op.table: self.table(name, b),
                row_subset=subset,
                op_rows=selected,
                shared=shared,
            )
            keys = FUNCTIONS[op.function].apply(call)
            written += int(np.asarray(keys).size)
            if self.watch is not None:
                self.watch(index, op.table, a, np.asarray(keys), call.store)
        record = op.to_json()
        record.update(
            index=index,
            where=None if op.source is None else str(op.source),
            applied_to=_action_names(self.actions, action_ids),
            entries=written,
        )
        return record

    def _select(
        self, space: FactoredSpace, pattern: Any, op: Op, index: int, what: str
    ) -> np.ndarray:
        try:
            return space.select(pattern)
        except PatternError as exc:
            raise op_error(op, index, f"{what}: {exc.message}", exc.hint or None) from None

    def result(self) -> LowerResult:
        n_a = self.actions.size
        R = np.zeros((self.states.size, n_a))
        for a in range(n_a):
            column = self.table("R", a)
            R[column.keys, a] = column.values
        return LowerResult(
            T=[self._csr("T", a) for a in range(n_a)],
            O=[self._csr("O", a) for a in range(n_a)],
            R=R,
            provenance=[],
        )

    def _csr(self, name: str, action: int):  # noqa: ANN202 - scipy type
        store = self.table(name, action)
        store.drop_zeros()
        return store.to_csr()


def _action_names(actions: FactoredSpace, ids: np.ndarray) -> list[str] | dict[str, int]:
    if ids.size <= 32:
        return [actions.name(int(a)) for a in ids]
    return {"count": int(ids.size)}


def _check_op(op: Op, index: int) -> None:
    if op.function not in FUNCTIONS:
        raise op_error(
            op, index, f"unknown function '{op.function}'", did_you_mean(op.function, FUNCTIONS)
        )
    spec = FUNCTIONS[op.function]
    if op.table not in TABLES:
        raise op_error(op, index, f"unknown table '{op.table}'", "expected 'T', 'O' or 'R'")
    if op.table not in spec.tables:
        allowed = ", ".join(spec.tables)
        raise op_error(
            op, index, f"'{op.function}' cannot edit table {op.table}", f"it works on {allowed}"
        )
    if not isinstance(op.params, Mapping):
        raise op_error(op, index, "params must be a mapping")
    for name in op.params:
        if name not in spec.params:
            allowed = sorted(spec.params) or ["(none)"]
            raise op_error(
                op,
                index,
                f"unknown parameter '{name}' for '{op.function}'",
                did_you_mean(str(name), allowed),
            )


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
        ``T``, ``O`` (CSR per action), ``R`` and the provenance records.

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
    """
    engine = _Engine(
        states,
        actions or FactoredSpace.flat(["act"], "action"),
        observations or FactoredSpace.flat(["none"], "observation"),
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
    """Compile a :class:`~compiler.model.Model` from lower-tier ops (see module docstring).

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
        ``applied_to`` (action names), ``entries`` (number of entries written).

    Raises
    ------
    ScenarioError
        For a malformed op (located at ``op.source``). Non-stochastic rows are *not* an
        error here; :func:`compiler.validate.check_model` reports them.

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
            masks[key] = _read(f"label '{key}'", lambda value=value: states.mask(value))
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


# -- tracing ---------------------------------------------------------------------------------
@dataclass(frozen=True)
class TraceStep:
    """One op that wrote a traced entry (or row), and the value before and after it.

    For a traced row (no column given) the values are row sums.
    """

    index: int
    op: Op
    action: str
    value_before: float
    value_after: float

    def describe(self) -> str:
        """``FILE:LINE:COL: op #3 (set T) on greet: 0 -> 0.8``."""
        where = f"{self.op.source}: " if self.op.source is not None else ""
        origin = ""
        if self.op.origin:
            origin = " [" + ", ".join(f"{k}={v}" for k, v in self.op.origin.items()) + "]"
        return (
            f"{where}op #{self.index} ({self.op.function} {self.op.table}) on "
            f"{self.action}: {self.value_before:.6g} -> {self.value_after:.6g}{origin}"
        )


def trace_entry(
    model_or_spaces: Model | tuple[FactoredSpace, FactoredSpace, FactoredSpace],
    table: str,
    action: str | int,
    row: str | int,
    col: str | int | None = None,
    ops: Sequence[Op] | None = None,
) -> list[TraceStep]:
    """Every op that wrote ``table[action][row, col]`` (or any entry of the row), in order.

    The ops are replayed on the single traced row (every lower-tier function is row-local),
    so tracing costs microseconds per op even for 10^5 states.

    Parameters
    ----------
    model_or_spaces : Model or (states, actions, observations)
        A compiled model (its ops are read back from ``Model.provenance``) or the spaces.
    table : {"T", "O", "R"}
    action : str or int
        Action name or index.
    row : str or int
        State (``T``: from-state, ``O``: end state, ``R``: state), by name or index.
    col : str or int, optional
        ``T``: to-state, ``O``: observation; omit for ``R`` or to trace the whole row
        (values are then row sums).
    ops : sequence of Op, optional
        The ops; default: read from the model's provenance.

    Returns
    -------
    list of TraceStep

    Examples
    --------
    >>> S = FactoredSpace.flat(["a", "b"])
    >>> A = FactoredSpace.flat(["go"], "action")
    >>> ops = [Op("set", "T", rows="a", cols="b", params={"value": 1.0}),
    ...        Op("set", "T", rows="a", cols="a", params={"value": 0.0})]
    >>> m = compile_ops(S, A, S, ops, b0="*", discount=0.9)
    >>> [(s.index, s.value_after) for s in trace_entry(m, "T", "go", "a", "b")]
    [(0, 1.0)]
    >>> [(s.index, s.value_after) for s in trace_entry(m, "T", "go", "a")]
    [(0, 2.0), (1, 1.0)]
    """
    if isinstance(model_or_spaces, Model):
        states, actions, observations = (
            model_or_spaces.states,
            model_or_spaces.actions,
            model_or_spaces.observations,
        )
        if ops is None:
            ops = [Op.from_json(record) for record in model_or_spaces.provenance]
    else:
        states, actions, observations = model_or_spaces
    if ops is None:
        raise ValueError("trace_entry needs the ops (or a model carrying them)")
    if table not in TABLES:
        raise ValueError(f"unknown table {table!r}; expected 'T', 'O' or 'R'")
    a = actions.index(action)
    r = states.index(row)
    c: int | None
    if table == "R":
        c = 0
    elif col is None:
        c = None
    else:
        c = (states if table == "T" else observations).index(col)
    steps: list[TraceStep] = []
    sign = -1.0 if isinstance(model_or_spaces, Model) and model_or_spaces.sense == "cost" else 1.0
    shown = sign if table == "R" else 1.0
    current = [_initial_value(table, r, c)]

    def watch(index: int, name: str, act: int, keys: np.ndarray, store: SparseTable) -> None:
        if name != table or act != a:
            return
        if c is None:
            touched = np.any(keys // store.n_cols == r)
            after = float(store.values[store.row_positions(np.array([r]))].sum())
        else:
            touched = np.any(keys == r * store.n_cols + c)
            after = store.get(r, c)
        if touched:
            step = TraceStep(index, ops[index], actions.name(a), shown * current[0], shown * after)
            steps.append(step)
        current[0] = after

    engine = _Engine(states, actions, observations, row_filter=np.array([r]), watch=watch)
    for i, op in enumerate(ops):
        engine.apply(op, i)
    return steps


def _initial_value(table: str, row: int, col: int | None) -> float:
    if table == "T":
        return 1.0 if col is None or col == row else 0.0
    return 0.0


def format_trace(steps: Sequence[TraceStep]) -> str:
    """One line per step (``TraceStep.describe``), or a note that no op wrote the entry.

    Examples
    --------
    >>> format_trace([])
    'no op wrote this entry (it keeps its initial value)'
    """
    if not steps:
        return "no op wrote this entry (it keeps its initial value)"
    return "\n".join(step.describe() for step in steps)
