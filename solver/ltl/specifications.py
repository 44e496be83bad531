"""A model's LTL specifications, parsed where they are used, errors at their YAML place.

A scenario names its specifications as text (``specifications:`` mapping a name to a formula,
``docs/scenario-format.md``); the scenario tier keeps them unparsed, with where each text
starts, in ``model.metadata["specifications"]`` (so it never imports the solver, and the
``.npz`` keeps them). The synthesis, ``pomdpc ltl --model`` and anything else that needs the
formulas calls :func:`model_specifications`, which parses each text with its place: a syntax
error, or a proposition that is not one of the model's state labels, is reported at the YAML
line and column of the offending character, e.g.
``grid.yaml:31:17: error: unknown proposition 'gaol' (did you mean 'goal'?)``.

Example
-------
>>> from compiler.ir.examples import tiger
>>> model = tiger()
>>> model.labels = {"left": model.labels.get("left", [True, False])}
>>> model.metadata["specifications"] = {
...     "safe": {"text": "G !left", "file": "tiger.yaml", "line": 50, "column": 9}}
>>> from solver.ltl.syntax import to_text
>>> {name: to_text(f) for name, f in model_specifications(model).items()}
{'safe': '(G (! left))'}
"""

from __future__ import annotations

from collections.abc import Mapping

from compiler.errors import Location, did_you_mean
from compiler.ir.model import Model
from solver.ltl.parser import LtlError, parse_ltl
from solver.ltl.syntax import Formula, propositions

__all__ = ["SPECIFICATIONS_KEY", "model_specifications", "parse_specification"]

#: Where a compiled model keeps its specifications: name -> {text, file, line, column}.
SPECIFICATIONS_KEY = "specifications"


def parse_specification(entry: Mapping[str, object], labels: Mapping[str, object]) -> Formula:
    """Parse one stored specification and check its propositions against ``labels``.

    Parameters
    ----------
    entry : mapping
        ``{"text": str, "file": str, "line": int, "column": int}``: the formula and where its
        first character stands in the scenario file.
    labels : mapping
        The model's state labels (only the names are read).

    Returns
    -------
    Formula

    Raises
    ------
    LtlError
        A syntax error, or a proposition that names no label, at its place in the file.
    """
    text = str(entry["text"])
    source, line, column = str(entry["file"]), int(entry["line"]), int(entry["column"])
    formula = parse_ltl(text, source=source, line=line, column=column)
    known = sorted(labels)
    for name, offset in _propositions_with_offsets(formula, text):
        if name not in labels:
            where = Location(source, line, column + offset if offset >= 0 else column)
            hint = did_you_mean(name, known) or (
                f"the model's labels are {', '.join(known)}" if known else "the model has no labels"
            )
            raise LtlError(f"unknown proposition '{name}'", where, hint)
    return formula


def model_specifications(model: Model) -> dict[str, Formula]:
    """Every specification of ``model``, parsed, in the order the scenario gives them.

    Parameters
    ----------
    model : Model
        A compiled model; ``model.metadata["specifications"]`` may be absent (no formulas).

    Returns
    -------
    dict of str to Formula

    Raises
    ------
    LtlError
        For the first specification that does not parse or names an unknown proposition.
    """
    stored = model.metadata.get(SPECIFICATIONS_KEY) or {}
    return {name: parse_specification(entry, model.labels) for name, entry in stored.items()}


def _propositions_with_offsets(formula: Formula, text: str) -> list[tuple[str, int]]:
    """Each proposition of ``formula`` with the offset of its first use in ``text``."""
    return sorted(((name, _offset(text, name)) for name in propositions(formula)),
                  key=lambda item: item[1])  # fmt: skip


def _offset(text: str, name: str) -> int:
    """Where the proposition ``name`` first stands as a word in ``text`` (-1: not found)."""
    start = 0
    while (at := text.find(name, start)) >= 0:
        before = text[at - 1] if at > 0 else " "
        after = text[at + len(name)] if at + len(name) < len(text) else " "
        if not (before.isalnum() or before == "_") and not (after.isalnum() or after == "_"):
            return at
        start = at + 1
    return -1
