"""SARSOP's ``.policy`` XML: alpha vectors exchanged with the APPL tools (pomdpsol, pomdpsim).

The layout, as pomdpsol writes it and pomdpsim reads it::

    <?xml version="1.0" encoding="ISO-8859-1"?>
    <Policy version="0.1" type="value" model="tiger.pomdp">
    <AlphaVector vectorLength="2" numObsValue="1" numVectors="2">
    <Vector action="1" obsValue="0">-34.2607 -50.0691</Vector>
    ...
    </AlphaVector>
    </Policy>

``action`` is 0-based. SARSOP's reader needs the ``<?xml`` line first, misreads
``SparseVector`` values and the last number of a ``Vector`` that is not followed by a space,
so we write dense ``Vector`` s, each number followed by a space, with ``repr`` digits (exact
round trip; SARSOP itself prints 6 significant digits). Both kinds are read.

**Mixed observability (MOMDP).** For a model with fully observed state variables (POMDPX
``fullyObs="true"``), SARSOP splits a state into ``(x, y)``: ``x`` joins the observed
variables, ``y`` the hidden ones, each in declaration order with the last variable fastest.
A vector then has ``vectorLength = |Y|`` entries and applies only to beliefs whose observed
part is ``x = obsValue`` (``numObsValue = |X|``). Our flat states enumerate every variable in
declaration order, so flat state ``s`` is the pair ``(x(s), y(s))`` of its digits.

- Writing a flat vector ``alpha`` in the MOMDP layout emits one ``Vector`` per ``x`` with
  ``alpha`` restricted to the states of that ``x`` (duplicates per ``x`` are dropped).
- Reading a MOMDP vector for ``x`` gives a flat vector equal to it on the states of ``x`` and
  to the floor ``min R / (1 - discount)`` elsewhere. That is still a valid lower bound (any
  policy earns at least the floor), and at beliefs concentrated on one ``x`` (all a MOMDP
  reaches) value and action are exactly SARSOP's.
- At an initial belief spread over several ``x``, SARSOP reports
  ``sum_x P(x) max_{alpha in Gamma_x} alpha . b(y | x)``: the value when ``x`` is seen before
  the first action. The flat model does not see it for free, so that figure is kept apart as
  ``info["momdp_value"]``; ``lower`` is a bound that holds for the flat model: the better of
  the flat vectors' value at ``b0`` and one Bellman backup of them at ``b0``
  (:func:`one_step_value`), after which ``x`` is known where it is observed.

**Which layout.** SARSOP reads a ``.pomdp`` flat and a POMDPX with ``fullyObs`` variables as
a MOMDP, and checks a policy file against that: ``pomdpsim delivery.pomdp`` stops with
"Vector length does not match problem unobserved state size" on a MOMDP-layout policy, and
pomdp_py (flat only) with "shapes (48,) and (16,) not aligned". So the layout follows the
model file the policy is for (:func:`~solver.policy.momdp.policy_layout`; ``pomdpc solve -o``
passes its MODEL, ``--policy-layout`` overrides). :func:`read_policy` accepts both layouts.

Examples
--------
>>> import tempfile, pathlib
>>> import numpy as np
>>> from solver.policy.alpha import AlphaVectorPolicy
>>> policy = AlphaVectorPolicy(np.array([[-34.2607, -50.0691], [-37.3018, -37.3018]]), [1, 2])
>>> path = pathlib.Path(tempfile.mkdtemp()) / "valve.policy"
>>> write_policy(policy, path)
>>> print(path.read_text().splitlines()[3])
<Vector action="1" obsValue="0">-34.2607 -50.0691 </Vector>
>>> read_policy(path).vectors.tolist() == policy.vectors.tolist()
True

Why this module is long: the writer and the reader of one file format, with the MOMDP layout
both need, belong together; a third of the lines are docstrings.
"""

from __future__ import annotations

import os
import xml.parsers.expat
from dataclasses import dataclass, field
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np

from compiler.atomic import atomic_text
from compiler.errors import Location, ModelFileError
from compiler.ir.model import Model, describe_content
from solver.policy.alpha import AlphaVectorPolicy
from solver.policy.momdp import Layout, MomdpLayout, policy_layout

# -- writing -------------------------------------------------------------------------------


def _format_row(row: np.ndarray) -> str:
    # every number followed by a space, as pomdpsol writes them: SARSOP's reader misreads
    # the last number when "</Vector>" follows it directly (pomdpsim then scores a tiger
    # policy worth 19.37 at -25, checked)
    return "".join(repr(float(v)) + " " for v in row)


def _momdp_rows(
    policy: AlphaVectorPolicy, layout: MomdpLayout
) -> list[tuple[int, int, np.ndarray]]:
    """``(action, obsValue, values)`` rows of the MOMDP layout, duplicates dropped.

    A flat vector gives one row per observed value; a MOMDP policy's vector (the search's
    own split, :attr:`AlphaVectorPolicy.layout`) is one row already.
    """
    rows = []
    for x in range(layout.num_x):
        if policy.layout is not None:
            mine = np.flatnonzero(policy.vector_x == x)
            actions, block = policy.actions[mine], policy.vectors[mine]
        else:
            states = np.flatnonzero(layout.x == x)
            order = np.argsort(layout.y[states])
            actions, block = policy.actions, policy.vectors[:, states[order]]
        seen: set[tuple[int, bytes]] = set()
        for action, values in zip(actions, block, strict=True):
            key = (int(action), values.tobytes())
            if key not in seen:
                seen.add(key)
                rows.append((int(action), x, values))
    return rows


def write_policy(
    policy: AlphaVectorPolicy,
    path: str | os.PathLike[str],
    model: Model | None = None,
    *,
    layout: Layout = "auto",
) -> None:
    """Write ``policy`` as a SARSOP ``.policy`` file, atomically.

    Parameters
    ----------
    policy : AlphaVectorPolicy
    path : path-like
    model : Model, optional
        Checks the vector length and names the model in the file; needed for the MOMDP
        layout.
    layout : {"auto", "flat", "momdp"}
        ``"auto"``: :func:`policy_layout` of ``model`` (flat for a model read from a
        ``.pomdp``, MOMDP for one with observed variables read from a POMDPX or not read from
        a file); to write for a given model file pass ``policy_layout(model, file)``.
        ``"momdp"`` on a model without observed variables is the flat layout.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> import numpy as np
    >>> from solver.policy.alpha import AlphaVectorPolicy
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "p.policy"
    >>> write_policy(AlphaVectorPolicy(np.array([[0.1, 1e-20]]), [0]), path)
    >>> path.read_text().splitlines()[2]
    '<AlphaVector vectorLength="2" numObsValue="1" numVectors="1">'
    """
    if not np.all(np.isfinite(policy.vectors)):
        raise ValueError("a .policy file cannot hold infinite or NaN vector entries")
    if model is not None and policy.num_states != model.num_states:
        raise ValueError(
            f"the policy's vectors have {policy.num_states} entries but the model has "
            f"{model.num_states} states"
        )
    split = MomdpLayout.of(model) if model is not None else policy.layout
    if layout == "momdp" and split is None:
        raise ValueError("the MOMDP layout needs the model (which variables are observed)")
    if layout == "auto":
        layout = policy_layout(model) if model is not None else "momdp"
    momdp = split is not None and not split.is_flat and layout == "momdp"
    if momdp:
        assert split is not None
        rows = _momdp_rows(policy, split)
        vector_length, num_obs = split.num_y, split.num_x
    else:
        if policy.layout is not None and (model is None or not model.discount < 1.0):
            raise ValueError(
                "flat vectors of a MOMDP policy need the model, with a discount below 1 "
                "(the floor min R / (1 - discount) fills the other observed values)"
            )
        vectors = policy.vectors
        if policy.layout is not None:
            assert model is not None
            vectors = policy.flat_vectors(float(model.R.min()) / (1.0 - model.discount))
        rows = [(int(a), 0, v) for a, v in zip(policy.actions, vectors, strict=True)]
        vector_length, num_obs = vectors.shape[1], 1
    model_name = model.metadata.get("source", model.name) if model is not None else "unknown"
    with atomic_text(path, encoding="ISO-8859-1") as out:
        out.write('<?xml version="1.0" encoding="ISO-8859-1"?>\n')
        out.write(
            f'<Policy version="0.1" type="value" model={quoteattr(Path(str(model_name)).name)}>\n'
        )
        out.write(
            f'<AlphaVector vectorLength="{vector_length}" numObsValue="{num_obs}" '
            f'numVectors="{len(rows)}">\n'
        )
        for action, obs, values in rows:
            out.write(
                f'<Vector action="{action}" obsValue="{obs}">{_format_row(values)}</Vector>\n'
            )
        out.write("</AlphaVector>\n</Policy>\n")


# -- reading -------------------------------------------------------------------------------


@dataclass
class _RawVector:
    action: int
    obs: int
    values: np.ndarray
    line: int
    column: int


@dataclass
class _RawPolicy:
    vector_length: int = -1
    num_obs: int = -1
    num_vectors: int = -1
    vectors: list[_RawVector] = field(default_factory=list)


class _PolicyParser:
    """Streams the file through expat, keeping line numbers for error messages."""

    def __init__(self, path: Path):
        self.path = path
        self.raw = _RawPolicy()
        self.stack: list[str] = []
        self.text: list[str] = []
        self.current: tuple[str, dict[str, str], int, int] | None = None
        self.entries: list[str] = []
        self.parser = xml.parsers.expat.ParserCreate()
        self.parser.StartElementHandler = self.start
        self.parser.EndElementHandler = self.end
        self.parser.CharacterDataHandler = self.text.append

    def _refuse_entities(self, data: bytes) -> None:
        """Raise at the ``<!DOCTYPE>`` of a file declaring an entity (expat would expand an
        internal one, an entity bomb among them, and silently drop an external one)."""

        doctype_at = [0]

        def start_doctype(*_: object) -> None:
            # expat is past '<!DOCTYPE name [' by now: step back to its '<'
            doctype_at[0] = data.rfind(b"<!DOCTYPE", 0, self.parser.CurrentByteIndex + 1)

        def entity(name: str, is_parameter: bool, *declaration: str | None) -> None:
            system_id = declaration[2]  # (value, base, systemId, publicId, notationName)
            start = doctype_at[0]
            line = data.count(b"\n", 0, max(start, 0)) + 1
            column = max(start, 0) - (data.rfind(b"\n", 0, max(start, 0)) + 1) + 1
            kind = "parameter entity" if is_parameter else "entity"
            described = (
                f"external {kind} '{name}' (SYSTEM '{system_id}')"
                if system_id is not None
                else f"{kind} '{name}'"
            )
            raise ModelFileError(
                f"the <!DOCTYPE> declares the {described}; entity declarations are refused",
                Location(str(self.path), line, column),
                "a SARSOP policy needs no DTD; remove the <!DOCTYPE>",
            )

        self.parser.StartDoctypeDeclHandler = start_doctype
        self.parser.EntityDeclHandler = entity

    def here(self) -> Location:
        return Location(
            str(self.path), self.parser.CurrentLineNumber, self.parser.CurrentColumnNumber + 1
        )

    def fail(self, message: str, hint: str | None = None, where: Location | None = None) -> None:
        raise ModelFileError(message, where or self.here(), hint)

    def integer(self, attrs: dict[str, str], name: str, tag: str) -> int:
        if name not in attrs:
            self.fail(f"<{tag}> has no '{name}' attribute")
        try:
            value = int(attrs[name])
        except ValueError:
            self.fail(f"<{tag}> {name}={attrs[name]!r} is not an integer")
        if value < 0:
            self.fail(f"<{tag}> {name}={value} is negative")
        return value

    def start(self, tag: str, attrs: dict[str, str]) -> None:
        parent = self.stack[-1] if self.stack else None
        expected = {None: "Policy", "Policy": "AlphaVector"}
        if parent in expected and tag != expected[parent]:
            self.fail(
                f"expected <{expected[parent]}> here, found <{tag}>",
                "this is not a SARSOP policy file" if parent is None else None,
            )
        if tag == "AlphaVector":
            raw = self.raw
            raw.vector_length = self.integer(attrs, "vectorLength", tag)
            raw.num_obs = self.integer(attrs, "numObsValue", tag)
            raw.num_vectors = self.integer(attrs, "numVectors", tag)
        elif parent == "AlphaVector":
            if tag not in ("Vector", "SparseVector"):
                self.fail(f"unexpected <{tag}> in <AlphaVector>", "expected <Vector>")
            self.current = (tag, dict(attrs), *self._position())
            self.entries = []
        elif parent == "SparseVector" and tag != "Entry":
            self.fail(f"unexpected <{tag}> in <SparseVector>", "expected <Entry>")
        self.stack.append(tag)
        self.text.clear()

    def _position(self) -> tuple[int, int]:
        return self.parser.CurrentLineNumber, self.parser.CurrentColumnNumber + 1

    def end(self, tag: str) -> None:
        self.stack.pop()
        text = "".join(self.text)
        self.text.clear()
        if tag == "Entry":
            self.entries.append(text)
        elif tag in ("Vector", "SparseVector") and self.current is not None:
            self._finish_vector(tag, text)

    def _finish_vector(self, tag: str, text: str) -> None:
        assert self.current is not None
        _, attrs, line, column = self.current
        where = Location(str(self.path), line, column)
        length = self.raw.vector_length
        if tag == "Vector":
            values = self._numbers(text, where)
            if values.size != length:
                self.fail(
                    f"<Vector> has {values.size} numbers but vectorLength is {length}",
                    where=where,
                )
        else:
            values = np.zeros(length)
            for entry in self.entries:
                pair = self._numbers(entry, where)
                if pair.size != 2 or not (0 <= pair[0] < length) or pair[0] != int(pair[0]):
                    self.fail(f"bad <Entry>{entry.strip()}</Entry> in <SparseVector>", where=where)
                values[int(pair[0])] = pair[1]
        action = self.integer(attrs, "action", tag)
        obs = self.integer(attrs, "obsValue", tag) if "obsValue" in attrs else 0
        if obs >= self.raw.num_obs:
            self.fail(
                f"obsValue={obs} is out of range (numObsValue is {self.raw.num_obs})", where=where
            )
        self.raw.vectors.append(_RawVector(action, obs, values, line, column))
        self.current = None

    def _numbers(self, text: str, where: Location) -> np.ndarray:
        try:
            values = np.array([float(token) for token in text.split()], dtype=np.float64)
        except ValueError as exc:
            raise ModelFileError(f"not a number in a vector: {exc}", where) from None
        if not np.all(np.isfinite(values)):
            self.fail("a vector holds an infinite or NaN entry", where=where)
        return values

    def parse(self) -> _RawPolicy:
        data = self.path.read_bytes()
        content = describe_content(data[:4096])
        if content != "UTF-16 text" and not data.lstrip(b"\xef\xbb\xbf").lstrip().startswith(b"<"):
            what = "text that does not start with '<'" if content == "text" else content
            hint = "expected a SARSOP .policy XML file"
            if content == "a zip archive":
                hint = "is it a pomdpc .npz policy? name it .npz"
            raise ModelFileError(
                f"not an XML file (it is {what})", Location(str(self.path), 1, 1), hint
            )
        self._refuse_entities(data)
        try:
            self.parser.Parse(data, True)
        except xml.parsers.expat.ExpatError as exc:
            raise ModelFileError(
                f"malformed XML: {xml.parsers.expat.errors.messages[exc.code]}",
                Location(str(self.path), exc.lineno, exc.offset + 1),
            ) from None
        except (LookupError, UnicodeError) as exc:  # an encoding Python does not know or decode
            raise ModelFileError(
                f"the XML declaration's encoding cannot be read ({exc})",
                Location(str(self.path), 1, 1),
            ) from None
        if self.raw.vector_length < 0:
            raise ModelFileError("no <AlphaVector> element", Location(str(self.path)))
        if len(self.raw.vectors) != self.raw.num_vectors:
            raise ModelFileError(
                f"numVectors says {self.raw.num_vectors} but the file holds "
                f"{len(self.raw.vectors)} vectors",
                Location(str(self.path)),
            )
        if not self.raw.vectors:
            raise ModelFileError("the policy holds no vectors", Location(str(self.path)))
        return self.raw


def _to_flat(raw: _RawPolicy, model: Model, path: Path) -> np.ndarray:
    """Flat vectors of a policy file for ``model`` (see the module docstring)."""
    stacked = np.array([v.values for v in raw.vectors])
    if raw.num_obs == 1 and raw.vector_length == model.num_states:
        return stacked
    layout = MomdpLayout.of(model)
    if (raw.num_obs, raw.vector_length) != (layout.num_x, layout.num_y):
        observed = ", ".join(model.observed_variables) or "none"
        raise ModelFileError(
            f"the policy has numObsValue={raw.num_obs} and vectorLength={raw.vector_length}, "
            f"but the model has {model.num_states} states, split by its fully observed "
            f"variables ({observed}) into {layout.num_x} x {layout.num_y}",
            Location(str(path)),
            "was the policy computed for another model?",
        )
    floor = float(model.R.min()) / (1.0 - model.discount) if model.discount < 1 else None
    if floor is None:
        raise ModelFileError(
            "a MOMDP policy needs a discount below 1 to be read as flat vectors",
            Location(str(path)),
        )
    flat = np.full((len(raw.vectors), model.num_states), floor)
    obs = np.array([v.obs for v in raw.vectors])
    for x in range(layout.num_x):
        states = np.flatnonzero(layout.x == x)
        rows = np.flatnonzero(obs == x)
        flat[np.ix_(rows, states)] = stacked[np.ix_(rows, layout.y[states])]
    return flat


def read_policy(path: str | os.PathLike[str], model: Model | None = None) -> AlphaVectorPolicy:
    """Read a SARSOP ``.policy`` file.

    Parameters
    ----------
    path : path-like
    model : Model, optional
        The model the policy is for: checks actions and sizes, maps a MOMDP layout onto flat
        states (required for one), and sets ``lower`` to the value at ``b0``.

    Returns
    -------
    AlphaVectorPolicy
        ``method="sarsop-xml"``; ``info`` has ``source``, ``numObsValue`` and
        ``vectorLength``.

    Raises
    ------
    ModelFileError
        With the file, line and column of what is wrong.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "two.policy"
    >>> _ = path.write_text('<?xml version="1.0"?><Policy><AlphaVector vectorLength="2" '
    ...     'numObsValue="1" numVectors="1"><Vector action="0" obsValue="0">1 2</Vector>'
    ...     '</AlphaVector></Policy>')
    >>> read_policy(path).vectors.tolist()
    [[1.0, 2.0]]
    """
    file = Path(path)
    if not file.is_file():
        raise ModelFileError("no such file", Location(str(file)))
    raw = _PolicyParser(file).parse()
    actions = np.array([v.action for v in raw.vectors], dtype=np.int64)
    if model is None:
        if raw.num_obs != 1:
            raise ModelFileError(
                f"the policy is in SARSOP's MOMDP layout (numObsValue={raw.num_obs})",
                Location(str(file)),
                "pass the model so observed and hidden states can be told apart",
            )
        vectors = np.array([v.values for v in raw.vectors])
    else:
        bad = next((v for v in raw.vectors if v.action >= model.num_actions), None)
        if bad is not None:
            raise ModelFileError(
                f"action={bad.action} is out of range (the model has {model.num_actions} "
                "actions, numbered from 0)",
                Location(str(file), bad.line, bad.column),
            )
        vectors = _to_flat(raw, model, file)
    policy = AlphaVectorPolicy(
        vectors=vectors,
        actions=actions,
        method="sarsop-xml",
        info={
            "source": str(file),
            "numObsValue": raw.num_obs,
            "vectorLength": raw.vector_length,
        },
    )
    if model is not None:
        policy.lower = policy.value(model.b0)
        if raw.num_obs > 1:
            policy.info["momdp_value"] = _momdp_value(raw, model)
            # one backup at b0 sees the observed part after the first step, where the
            # vectors are exact: a far tighter bound than the floor-filled vectors at b0
            policy.lower = max(policy.lower, one_step_value(model, policy.vectors, model.b0))
    return policy


def one_step_value(model: Model, vectors: np.ndarray, belief: np.ndarray) -> float:
    """``max_a R(b, a) + discount * sum_o max_k alpha_k . (b T_a diag(O_a[:, o]))``.

    One Bellman backup at ``belief`` of the value function ``max_k alpha_k . b``; a lower
    bound when the vectors are one (a backup of a lower bound is a lower bound).

    Examples
    --------
    >>> import numpy as np
    >>> from compiler.ir.examples import tiger
    >>> listen_forever = np.full((1, 2), -20.0)
    >>> one_step_value(tiger(), listen_forever, np.array([0.5, 0.5]))
    -20.0
    """
    best = -np.inf
    for action in range(model.num_actions):
        predicted = model.T[action].T @ belief
        joint = model.O[action].multiply(predicted[:, None]).tocsc()  # P(s', o | b, a)
        future = np.asarray((joint.T @ vectors.T).max(axis=1)).ravel()  # per observation
        seen = np.asarray(joint.sum(axis=0)).ravel() > 0.0
        value = float(belief @ model.R[:, action]) + model.discount * float(future[seen].sum())
        best = max(best, value)
    return best


def _momdp_value(raw: _RawPolicy, model: Model) -> float:
    """SARSOP's value of ``b0``: ``sum_x P(x) max_{alpha in Gamma_x} alpha . b(y | x)``."""
    layout = MomdpLayout.of(model)
    stacked = np.array([v.values for v in raw.vectors])
    obs = np.array([v.obs for v in raw.vectors])
    total = 0.0
    for x in np.unique(layout.x[model.b0 > 0]):
        states = np.flatnonzero(layout.x == x)
        conditional = np.zeros(layout.num_y)
        conditional[layout.y[states]] = model.b0[states]
        rows = stacked[obs == x]
        if rows.size == 0:
            return float("-inf")
        total += float(np.max(rows @ conditional))  # P(x) * max alpha . b(y | x)
    return total
