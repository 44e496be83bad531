"""The lower-tier op: one ``function(table, k, m, n)`` call of seed 002 IV.F.

:class:`Op` is the unit H-scenario's YAML ``ops:`` entries and the upper tier's rules compile
to; :mod:`compiler.lower.build` applies lists of them. Import it from :mod:`compiler.lower.build`.

Examples
--------
>>> op = Op("add", "R", actions="listen", params={"value": -1})
>>> Op.from_json(op.to_json()) == op
True
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from compiler.errors import Location
from compiler.ir.space import Pattern

#: The tables an op may edit.
TABLES = ("T", "O", "R")


@dataclass(frozen=True)
class Op:
    """One lower-tier call: ``function(table, k, m, n)`` of seed 002 IV.F.

    Parameters
    ----------
    function : str
        One of :data:`compiler.lower.functions.FUNCTIONS`: ``set``, ``add``, ``scale``,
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
