"""Op templates of block classes: ``$references``, arithmetic and ``foreach``.

A block class's ``ops`` (ontology/classes.yaml) are templates of lower-tier ops. When a rule
names an instance, every string in a template is evaluated against an :class:`Environment`:

- ``"$successProbability"``: a parameter of the block instance (any type: a number, a
  name, a list or a table);
- ``"$peer.engagement"``, ``"$location.value"``, ``"$target.variable"``,
  ``"$object.storedAt"``: a parameter of a rule argument (``.value`` of a location
  defaults to the instance's name);
- ``"$outcome.dialog"``: a field of a table parameter; ``"$each.key"``, ``"$each.value"``,
  ``"$each.share"``: the current entry of a ``foreach``;
- ``"1 - $successProbability * $peer.engagement"``: arithmetic (``+ - * /``, parentheses,
  numbers) over numeric references, evaluated safely (no Python ``eval``).

Every parameter read is recorded (:attr:`Environment.used`) with the instance that supplied
it, which becomes the op's ``origin["parameters"]``.

Examples
--------
>>> env = Environment({"": {"p": Value(0.8, "Greet0", "Greet0")}})
>>> env.evaluate("1 - $p"), env.evaluate({"effect": {}, "value": "$p"})
(0.2, {'effect': {}, 'value': 0.8})
"""

from __future__ import annotations

import ast
import operator
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

_REFERENCE = re.compile(r"\$([A-Za-z_]\w*)(?:\.([A-Za-z_]\w*))?")
_OPERATORS: dict[type, Callable[..., float]] = {
    ast.Add: operator.add,
    ast.Sub: operator.sub,
    ast.Mult: operator.mul,
    ast.Div: operator.truediv,
    ast.USub: operator.neg,
    ast.UAdd: operator.pos,
}


class TemplateError(ValueError):
    """A template that cannot be evaluated (missing parameter, bad arithmetic, ...).

    ``hint`` suggests a fix; the upper tier turns it into a located ScenarioError.
    """

    def __init__(self, message: str, hint: str = ""):
        super().__init__(message)
        self.message = message
        self.hint = hint


@dataclass(frozen=True)
class Value:
    """A parameter value and its provenance.

    Parameters
    ----------
    value : object
    instance : str
        The instance whose parameter it is (the block, or a rule argument).
    supplier : str
        Who set it: that instance, an ancestor instance, or ``"class NAME"``.
    overrides : tuple of str
        Ancestors whose value was overridden.
    """

    value: Any
    instance: str
    supplier: str
    overrides: tuple[str, ...] = ()

    def to_json(self) -> dict[str, Any]:
        """The JSON-ready record stored in ``Op.origin["parameters"]``."""
        return {
            "instance": self.instance,
            "from": self.supplier,
            "value": self.value,
            "overrides": list(self.overrides),
        }


#: Scope -> parameter name -> Value. Scope ``""`` is the block instance; others are rule
#: argument roles (``peer``, ``location``, ...) and ``each``.
Scopes = Mapping[str, Mapping[str, Value]]


@dataclass
class Environment:
    """What ``$references`` in a template resolve to, and a record of what was used.

    Parameters
    ----------
    scopes : mapping
        ``{"": block parameters, "peer": ..., "location": ..., "each": ...}``.
    missing : mapping, optional
        Scope -> a hint for references into a scope that is absent (e.g. a ``"*"`` argument).
    unset : mapping, optional
        Scope -> declared parameters without a value -> the error message and hint.
    """

    scopes: Scopes
    missing: Mapping[str, str] = field(default_factory=dict)
    unset: Mapping[str, Mapping[str, str]] = field(default_factory=dict)
    used: dict[str, Value] = field(default_factory=dict)

    def with_scope(self, name: str, values: Mapping[str, Value]) -> Environment:
        """A copy with one more scope (sharing the ``used`` record)."""
        child = Environment({**self.scopes, name: values}, self.missing, self.unset)
        child.used = self.used
        return child

    # -- references ------------------------------------------------------------------
    def lookup(self, head: str, tail: str | None) -> Any:
        """The value of ``$head`` or ``$head.tail`` (see the module docstring)."""
        if tail is not None and head in self.scopes and head != "":
            return self._read(head, tail, f"{head}.{tail}")
        if tail is not None and head in self.missing:
            raise TemplateError(f"'${head}.{tail}' needs a {head} argument", self.missing[head])
        value = self._read("", head, head)
        if tail is None:
            return value
        if not isinstance(value, Mapping) or tail not in value:
            fields = ", ".join(sorted(value)) if isinstance(value, Mapping) else "none"
            raise TemplateError(
                f"'${head}.{tail}': '{head}' has no field '{tail}'", f"its fields: {fields}"
            )
        return value[tail]

    def _read(self, scope: str, name: str, shown: str) -> Any:
        values = self.scopes.get(scope, {})
        if name in self.unset.get(scope, {}):
            raise TemplateError(*self.unset[scope][name].split("\n", 1))
        if name not in values:
            owner = "the block" if scope == "" else f"the {scope} argument"
            raise TemplateError(
                f"'${shown}': {owner} has no parameter '{name}'",
                "declare it in ontology/classes.yaml and set it in an instance",
            )
        found = values[name]
        if scope != "each":
            self.used[shown] = found
        return found.value

    # -- evaluation ------------------------------------------------------------------
    def evaluate(self, template: Any) -> Any:
        """Evaluate a template value: strings are resolved, containers recursively.

        Parameters
        ----------
        template : object
            A template (from YAML): string, number, list, mapping (keys are evaluated too).

        Returns
        -------
        object
            The value with every reference replaced; lists that contain lists are
            flattened one level (``[$goal, $wrong]`` with ``wrong`` a list).
        """
        if isinstance(template, str):
            return self._string(template)
        if isinstance(template, Mapping):
            return {str(self.evaluate(k)): self.evaluate(v) for k, v in template.items()}
        if isinstance(template, list):
            out: list[Any] = []
            for item in template:
                value = self.evaluate(item)
                out.extend(value if isinstance(value, list) else [value])
            return out
        return template

    def _string(self, text: str) -> Any:
        whole = _REFERENCE.fullmatch(text.strip())
        if whole:
            return self.lookup(whole.group(1), whole.group(2))
        if "$" not in text:
            return text
        names: dict[str, float] = {}

        def placeholder(match: re.Match[str]) -> str:
            value = self.lookup(match.group(1), match.group(2))
            if isinstance(value, bool) or not isinstance(value, int | float):
                raise TemplateError(
                    f"'{match.group(0)}' in '{text}' is {value!r}, not a number",
                    "arithmetic works on numeric parameters only",
                )
            key = f"_v{len(names)}"
            names[key] = float(value)
            return key

        expression = _REFERENCE.sub(placeholder, text)
        return arithmetic(expression, names, text)


def arithmetic(expression: str, names: Mapping[str, float], shown: str | None = None) -> float:
    """Evaluate ``+ - * /`` arithmetic over numbers and ``names`` (no other Python).

    Parameters
    ----------
    expression : str
    names : mapping
        Variable values.
    shown : str, optional
        The text to name in errors.

    Returns
    -------
    float

    Examples
    --------
    >>> arithmetic("1 - x * (y + 1)", {"x": 0.5, "y": 0.2})
    0.4
    """
    shown = shown or expression
    try:
        tree = ast.parse(expression.strip(), mode="eval")
    except SyntaxError:
        raise TemplateError(f"cannot read '{shown}' as arithmetic") from None

    def walk(node: ast.AST) -> float:
        if isinstance(node, ast.Expression):
            return walk(node.body)
        if isinstance(node, ast.Constant) and isinstance(node.value, int | float):
            return float(node.value)
        if isinstance(node, ast.Name) and node.id in names:
            return names[node.id]
        if isinstance(node, ast.BinOp) and type(node.op) in _OPERATORS:
            return _OPERATORS[type(node.op)](walk(node.left), walk(node.right))
        if isinstance(node, ast.UnaryOp) and type(node.op) in _OPERATORS:
            return _OPERATORS[type(node.op)](walk(node.operand))
        raise TemplateError(f"'{shown}' may use numbers, references and + - * / only")

    try:
        return round(walk(tree), 15)
    except ZeroDivisionError:
        raise TemplateError(f"'{shown}' divides by zero") from None
