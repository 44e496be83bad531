"""Cassandra ``.pomdp`` files: read the whole grammar, write the canonical form.

:func:`read` accepts everything pomdp-solve's parser does (names or counts, ``*``, ``uniform``,
``identity``, ``reset``, rows and matrices spanning lines, ``start include/exclude``,
``values: cost``, rewards per ``(s, a, s', z)``) and reports a malformed file as
``FILE:LINE:COL: error: ...`` (:class:`~compiler.errors.ModelFileError`). The quirks real
benchmark files have load with a located :class:`~compiler.errors.PomdpcWarning`, also kept in
``model.metadata["warnings"]`` for ``pomdpc validate``.

:func:`write` emits the canonical form every reader tried accepts (formats.md section 1):
``values: reward``, a full ``start:`` vector, one line per non-zero (``T: a : s : s' p``,
``O: a : s' : z p``, ``R: a : s : * : * r``), numbers as shortest round-trip ``repr``. Names
are mangled to ``[A-Za-z][A-Za-z0-9_-]*`` (``A|B|C`` becomes ``A_B_C``); when that loses
anything (factored spaces, mangled names, a cost model) a ``# pomdpc-names:`` JSON comment
keeps the original spaces, and :func:`read` restores them, so a factored model round-trips.

Examples
--------
>>> import tempfile, pathlib, numpy as np
>>> from compiler.ir.model import Model
>>> from compiler.ir.space import FactoredSpace, Variable
>>> S = FactoredSpace([Variable("door", ("open", "shut")), Variable("lamp", ("off", "on"))])
>>> A = FactoredSpace.flat(["wait"], "action"); Z = FactoredSpace.flat(["see"], "observation")
>>> m = Model(S, A, Z, [np.eye(4)], [np.ones((4, 1))], np.arange(4.0).reshape(4, 1),
...           np.full(4, 0.25), 0.9)
>>> path = pathlib.Path(tempfile.mkdtemp()) / "door.pomdp"
>>> write(m, path)
>>> [line for line in path.read_text().splitlines() if line.startswith("states")]
['states: open_off open_on shut_off shut_on']
>>> bool(read(path).allclose(m))
True
"""

from __future__ import annotations

import json
import os
import re
import warnings
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import scipy.sparse as sp

from compiler.atomic import atomic_text
from compiler.errors import Location, ModelFileError, PomdpcWarning, ValidationError
from compiler.formats.cassandra.parser import COUNT_PREFIX, KEYWORDS, CassandraParser
from compiler.ir.check import TOLERANCES, refuse_invalid, unrevealed_observed
from compiler.ir.model import Model, describe_content
from compiler.ir.space import FactoredSpace, Variable

#: the variable names a flat space read from a ``.pomdp`` file gets
VARIABLE_NAMES = {"states": "state", "actions": "action", "observations": "observation"}
NAMES_HEADER = "pomdpc-names:"
_HEADER_LINE = re.compile(r"^#[ \t]*pomdpc-names:[ \t]*(\{.*\})[ \t]*\r?$", re.MULTILINE)
_ILLEGAL_NAME_CHARS = re.compile(r"[^A-Za-z0-9_\-]")
_LEGAL_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_\-]*\Z")


# -- reading ---------------------------------------------------------------------------
def read(path: str | os.PathLike[str]) -> Model:
    """Read a Cassandra ``.pomdp`` file.

    Parameters
    ----------
    path : path-like
        The file.

    Returns
    -------
    Model
        Flat spaces named as in the file (``s0, s1, ...`` / ``a0`` / ``o0`` where it gives
        counts, listed in ``metadata["counts"]``), or the factored spaces of a
        ``# pomdpc-names:`` header. Costs (``values: cost``) are stored as ``R = -cost`` with
        ``sense = "cost"``. A file without ``observations:`` is an MDP: its observations are
        the states, observed exactly (``metadata["mdp"]``).

    Raises
    ------
    ModelFileError
        ``FILE:LINE:COL`` of the first problem: a syntax error, an unknown name, an index out
        of range, a row or start belief not summing to 1 (``TOLERANCES.typed`` of
        :mod:`compiler.ir.check`), a missing file.

    Warns
    -----
    PomdpcWarning
        For quirks accepted: discount 1.0, ``values: rewards``, a start belief off by more
        than ``TOLERANCES.exact`` (renormalised), states with empty rows, ``start: N``.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "one.pomdp"
    >>> _ = path.write_text("discount: 0.5 states: 1 actions: go observations: z "
    ...                     "T: * identity O: * uniform R: go : * : * : * 2")
    >>> m = read(path)
    >>> m.states.names(), float(m.R[0, 0])
    (['s0'], 2.0)
    """
    file = Path(path)
    text = _read_text(file)
    if text.startswith("\ufeff"):
        text = text[1:]
        bom = PomdpcWarning(
            "the file starts with a UTF-8 byte-order mark (pomdp-solve rejects it)",
            Location(str(file), 1, 1),
        )
    else:
        bom = None
    raw = CassandraParser(text, str(file)).parse()
    found = [bom] if bom is not None else []
    found += raw.warnings
    spaces = {
        key: FactoredSpace.flat(getattr(raw, key), VARIABLE_NAMES[key])
        for key in ("states", "actions", "observations")
    }
    sense = raw.sense
    header = _find_header(text)
    if header is not None:
        restored, header_sense, problem = _restore_spaces(header.group(1), raw)
        if problem is None:
            spaces.update(restored)
            sense = header_sense or sense
        else:
            line = text.count("\n", 0, header.start()) + 1
            found.append(
                PomdpcWarning(
                    f"ignored the '# {NAMES_HEADER}' comment: {problem}",
                    Location(str(file), line, 1),
                    "the names declared in the file are used instead",
                )
            )
    metadata: dict[str, Any] = {"source": str(file), "format": "pomdp", "warnings": []}
    if raw.counts:
        metadata["counts"] = raw.counts
    if raw.mdp:
        metadata["mdp"] = True
    model = Model(
        states=spaces["states"],
        actions=spaces["actions"],
        observations=spaces["observations"],
        T=raw.T,
        O=raw.O,
        R=raw.R,
        b0=raw.b0,
        discount=raw.discount,
        sense=sense,  # type: ignore[arg-type]
        name=file.stem,
        metadata=metadata,
    )
    if header is not None:
        comment = Location(str(file), text.count("\n", 0, header.start()) + 1, 1)
        found += _unmark_unrevealed(model, comment)
    # the one checker, as every reader applies it (issue 11): the parser has refused rows and
    # start beliefs at their lines; this catches whatever else the checker calls an error
    refuse_invalid(model, TOLERANCES.typed, Location(str(file)), empty_rows="warning")
    for warning in found:
        warnings.warn(warning, stacklevel=2)
    model.metadata["warnings"] = [w.format() for w in found]
    return model


def _unmark_unrevealed(model: Model, where: Location) -> list[PomdpcWarning]:
    """Clear the ``observed`` mark of every state variable ``O`` does not reveal.

    A ``.pomdp`` file has no notion of an observed variable; only our ``# pomdpc-names:``
    comment brings the marks, and ``Variable.observed`` promises that ``O`` reveals the
    variable (docs/formats.md). A mark the file's ``O`` does not back is dropped with a
    warning, so the model means what the file says. Changes ``model`` in place.

    Parameters
    ----------
    model : Model
        As read, with the spaces of the comment.
    where : Location
        The comment's line, where the warnings point.

    Returns
    -------
    list of PomdpcWarning
        One per mark dropped.
    """
    dropped: list[PomdpcWarning] = []
    while (violation := unrevealed_observed(model)) is not None:
        name, action, obs, first, second = violation
        position = model.states.position(name)
        variables = list(model.states.variables)
        values = variables[position].values
        variables[position] = Variable(name, values)
        digits = model.states.decode(np.array([first, second]))[:, position]
        model.states = FactoredSpace(variables)
        dropped.append(
            PomdpcWarning(
                f"the '# {NAMES_HEADER}' comment marks '{name}' observed, but under action "
                f"'{model.actions.name(action)}' observation '{model.observations.name(obs)}' "
                f"comes from states with {name} '{values[digits[0]]}' and "
                f"'{values[digits[1]]}'",
                where,
                f"'{name}' is read as not observed (observed means O reveals it)",
            )
        )
    return dropped


def _find_header(text: str) -> re.Match[str] | None:
    """The ``# pomdpc-names:`` line among the comment lines that open the file."""
    position = 0
    while text.startswith("#", position):
        match = _HEADER_LINE.match(text, position)
        if match is not None:
            return match
        end = text.find("\n", position)
        if end < 0:
            return None
        position = end + 1
    return None


def read_file_bytes(file: Path) -> bytes:
    """The bytes of a model file; a missing or unreadable file is a :class:`ModelFileError`.

    Examples
    --------
    >>> read_file_bytes(Path("no/such.pomdp"))
    Traceback (most recent call last):
    ...
    compiler.errors.ModelFileError: no/such.pomdp: error: no such file
    """
    try:
        return file.read_bytes()
    except FileNotFoundError:
        raise ModelFileError("no such file", Location(str(file))) from None
    except OSError as exc:
        raise ModelFileError(f"cannot read the file: {exc.strerror}", Location(str(file))) from None


#: What :func:`~compiler.ir.model.describe_content` calls files that are no ``.pomdp`` text.
NOT_POMDP_TEXT = (
    "an empty file",
    "a blank file",
    "a zip archive",
    "binary data",
    "UTF-16 text",
    "UTF-32 text",
)


def _read_text(file: Path) -> str:
    data = read_file_bytes(file)
    content = describe_content(data[:4096])
    if content in NOT_POMDP_TEXT:
        hint = None if content.endswith("file") else "a .pomdp file is plain text"
        if content == "a zip archive":
            hint = "is it a pomdpc .npz model? name it .npz"
        elif content.startswith("UTF-"):
            hint = "re-save it as UTF-8, e.g. with iconv -f UTF-16 -t UTF-8"
        raise ModelFileError(
            f"not a .pomdp file (it is {content})", Location(str(file), 1, 1), hint
        )
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        column = exc.start - (data.rfind(b"\n", 0, exc.start) + 1) + 1
        raise ModelFileError(
            f"byte 0x{data[exc.start]:02x} is not UTF-8 text",
            Location(str(file), line, column),
            "a .pomdp file is plain text",
        ) from None


def _restore_spaces(
    payload: str, raw: Any
) -> tuple[dict[str, FactoredSpace], str | None, str | None]:
    """Spaces of a ``# pomdpc-names:`` header, checked against the declared names."""
    try:
        data = json.loads(payload)
        spaces = {
            key: FactoredSpace.from_json(data[key])
            for key in ("states", "actions", "observations")
            if key in data
        }
    except (ValueError, KeyError, TypeError) as exc:
        return {}, None, f"it is not valid ({exc})"
    for key, space in spaces.items():
        declared = getattr(raw, key)
        if space.size != len(declared):
            return {}, None, f"it has {space.size} {key}, the file declares {len(declared)}"
        expected = _declared_names(space.names(), key)
        if expected != list(declared):
            return {}, None, f"its {key} do not match the names declared in the file"
    sense = data.get("sense")
    return spaces, sense if sense in ("reward", "cost") else None, None


# -- writing ---------------------------------------------------------------------------
def mangle_names(names: Sequence[str]) -> list[str]:
    """Turn names into distinct legal ``.pomdp`` names (``[A-Za-z][A-Za-z0-9_-]*``).

    Legal names that are not keywords stay; the others have each illegal character replaced
    by ``_``, an ``x`` put in front when they do not start with a letter, ``_`` appended to a
    keyword, and ``_2``, ``_3``, ... appended until they clash with no other name.

    Parameters
    ----------
    names : sequence of str

    Returns
    -------
    list of str
        The mangled names, in the same order.

    Examples
    --------
    >>> mangle_names(["Hall|Idle", "reset", "2nd", "Hall_Idle"])
    ['Hall_Idle_2', 'reset_', 'x2nd', 'Hall_Idle']
    """
    kept = [bool(_LEGAL_NAME.match(n)) and n not in KEYWORDS for n in names]
    used = {n for n, keep in zip(names, kept, strict=True) if keep}
    out = []
    for name, keep in zip(names, kept, strict=True):
        if keep:
            out.append(name)
            continue
        base = _ILLEGAL_NAME_CHARS.sub("_", name) or "x"
        if not base[0].isalpha():
            base = "x" + base
        if base in KEYWORDS:
            base += "_"
        candidate, k = base, 2
        while candidate in used:
            candidate, k = f"{base}_{k}", k + 1
        used.add(candidate)
        out.append(candidate)
    return out


def _declared_names(names: Sequence[str], key: str) -> list[str]:
    """The names :func:`write` declares for a space (count form gives numbered names)."""
    if _is_numbered(names, key):
        return list(names)
    return mangle_names(names)


def _is_numbered(names: Sequence[str], key: str) -> bool:
    prefix = COUNT_PREFIX[key]
    return all(name == f"{prefix}{k}" for k, name in enumerate(names))


def _number(value: float) -> str:
    """Shortest round-trip text of a finite float, never ``-0.0``."""
    return repr(float(value) + 0.0)


def _check_writable(model: Model) -> None:
    for kind, matrices in (("T", model.T), ("O", model.O)):
        for a, matrix in enumerate(matrices):
            if matrix.nnz and not (np.isfinite(matrix.data).all() and matrix.data.min() >= 0):
                raise ValidationError(
                    f"{kind} of action '{model.actions.name(a)}' has negative or non-finite "
                    "probabilities; a .pomdp file cannot hold them",
                    hint="run 'pomdpc validate' on the model",
                )
    for what, values in (("R", model.R), ("the start belief", model.b0)):
        if not np.isfinite(values).all():
            raise ValidationError(f"{what} has non-finite values; a .pomdp file cannot hold them")
    if model.b0.min() < 0:
        raise ValidationError("the start belief has negative entries")


def write(model: Model, path: str | os.PathLike[str]) -> None:
    """Write ``model`` as a canonical Cassandra ``.pomdp`` file, atomically.

    Parameters
    ----------
    model : Model
        Any model with finite values and non-negative probabilities.
    path : path-like
        The output file (its folder is created).

    Raises
    ------
    ValidationError
        If the model holds values a ``.pomdp`` file cannot express (NaN, negative
        probabilities).

    Examples
    --------
    >>> import tempfile, pathlib, numpy as np
    >>> from compiler.ir.model import Model
    >>> from compiler.ir.space import FactoredSpace
    >>> m = Model(FactoredSpace.flat(["a b"]), FactoredSpace.flat(["go"], "action"),
    ...           FactoredSpace.flat(["z"], "observation"), [np.eye(1)], [np.eye(1)],
    ...           np.array([[-0.0]]), np.ones(1), 0.5)
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "m.pomdp"
    >>> write(m, path)
    >>> print(path.read_text())  # doctest: +NORMALIZE_WHITESPACE
    # pomdpc: model 'model'
    # pomdpc-names: {"states":[{"name":"state","values":["a b"],"observed":false}]}
    discount: 0.5
    values: reward
    states: a_b
    actions: go
    observations: z
    start: 1.0
    T: go : a_b : a_b 1.0
    O: go : a_b : z 1.0
    """
    _check_writable(model)
    with atomic_text(path) as handle:
        for line in _lines(model):
            handle.write(line)
            handle.write("\n")


def _lines(model: Model) -> Iterator[str]:
    spaces = {"states": model.states, "actions": model.actions, "observations": model.observations}
    declared: dict[str, list[str]] = {}
    references: dict[str, list[str]] = {}
    header: dict[str, Any] = {}
    numbered: dict[str, bool] = {}
    for key, space in spaces.items():
        names = space.names()
        numbered[key] = _is_numbered(names, key)
        declared[key] = names if numbered[key] else mangle_names(names)
        references[key] = [str(k) for k in range(len(names))] if numbered[key] else declared[key]
        if space != FactoredSpace.flat(declared[key], VARIABLE_NAMES[key]):
            header[key] = space.to_json()
    if model.sense == "cost":
        header["sense"] = "cost"
    yield f"# pomdpc: model {model.name!r}"
    if header:
        yield f"# {NAMES_HEADER} {json.dumps(header, separators=(',', ':'))}"
    yield f"discount: {_number(model.discount)}"
    yield "values: reward"
    for key in spaces:
        if numbered[key]:
            yield f"{key}: {len(declared[key])}"
        else:
            yield f"{key}: {' '.join(declared[key])}"
    yield "start: " + " ".join(_number(p) for p in model.b0.tolist())
    S, A, Z = references["states"], references["actions"], references["observations"]
    for a, matrix in enumerate(model.T):
        yield from _matrix_lines("T", A[a], matrix, S, S)
    for a, matrix in enumerate(model.O):
        yield from _matrix_lines("O", A[a], matrix, S, Z)
    for a in range(model.num_actions):
        column = model.R[:, a]
        for s in np.flatnonzero(column).tolist():
            yield f"R: {A[a]} : {S[s]} : * : * {_number(column[s])}"


def _matrix_lines(
    kind: str, action: str, matrix: sp.csr_matrix, rows: list[str], cols: list[str]
) -> Iterator[str]:
    row_of = np.repeat(np.arange(matrix.shape[0]), np.diff(matrix.indptr)).tolist()
    for r, c, value in zip(row_of, matrix.indices.tolist(), matrix.data.tolist(), strict=True):
        yield f"{kind}: {action} : {rows[r]} : {cols[c]} {value!r}"
