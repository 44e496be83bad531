"""POMDPX, APPL/SARSOP's factored XML: :func:`read` and :func:`write`.

:func:`write` emits a factored file when the model's dynamics factor: one ``<StateVar>`` per
state variable (``fullyObs`` from :attr:`Variable.observed`, so SARSOP solves a MOMDP), one
``<CondProb>`` per variable over its true parents only, one ``<ObsVar>`` per observation
variable when ``O`` factors too, rewards as one ``<Func>`` over the variables they depend on,
and the initial belief per variable. When ``T`` (or ``b0``) is not the product of
per-variable conditionals, the states are written as one joint ``<StateVar>`` instead (and
likewise the observations). The file begins with ``<?xml`` (SARSOP sniffs it), uses only
``TBL`` tables, ``identity`` where a variable keeps its value, and ``uniform`` nowhere.
Original names and spaces travel in ``<Description>`` as ``pomdpc-names: {json}``, so
:func:`read` gives back the model's own spaces. A ``fullyObs`` variable the ``<ObsFunction>``
does not reveal is folded into the observations (:func:`fold_unrevealed`), so that
``Variable.observed`` means what it means everywhere: ``O`` reveals it.

Examples
--------
>>> import tempfile, pathlib, numpy as np
>>> from compiler.ir.model import Model
>>> from compiler.ir.space import FactoredSpace, Variable
>>> S = FactoredSpace([Variable("power", ("off", "on"), observed=True),
...                    Variable("valve", ("ok", "leaking"))])
>>> A = FactoredSpace.flat(["wait", "toggle"], "action")
>>> Z = FactoredSpace([Variable("power", ("off", "on")), Variable("sensor", ("dry", "wet"))])
>>> keep, flip = np.eye(2), np.array([[0.0, 1.0], [1.0, 0.0]])
>>> leak = np.array([[0.9, 0.1], [0.0, 1.0]])
>>> T = [np.kron(keep, leak), np.kron(flip, leak)]
>>> O = [np.kron(keep, [[0.8, 0.2], [0.3, 0.7]])] * 2  # reveals the power, as observed means
>>> m = Model(S, A, Z, T, O, np.zeros((4, 2)), np.array([0.8, 0.2, 0, 0]), 0.95)
>>> path = pathlib.Path(tempfile.mkdtemp()) / "valve.pomdpx"
>>> write(m, path)
>>> text = path.read_text()
>>> text.startswith("<?xml"), text.count("<StateVar "), 'fullyObs="true"' in text
(True, 2, True)
>>> bool(read(path).allclose(m))
True
"""

from __future__ import annotations

import json
import os
import re
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import scipy.sparse as sp

from compiler.errors import ValidationError
from compiler.formats.cassandra.file import read_file_bytes
from compiler.formats.pomdpx.reader import PomdpxReader, build_arrays
from compiler.formats.pomdpx.writer import NAMES_HEADER, write_pomdpx, written_spaces
from compiler.formats.pomdpx.xml_tree import parse_text
from compiler.ir.check import TOLERANCES, check_model, errors, unrevealed_observed
from compiler.ir.model import Model
from compiler.ir.space import FactoredSpace, Variable

_HEADER = re.compile(r"pomdpc-names:\s*(\{.*\})", re.DOTALL)


def read(path: str | os.PathLike[str]) -> Model:
    """Read a POMDPX file.

    Parameters
    ----------
    path : path-like
        The ``.pomdpx`` file.

    Returns
    -------
    Model
        States as a :class:`FactoredSpace` with one variable per ``<StateVar>`` (declaration
        order, last fastest, ``observed`` from ``fullyObs``), named after ``vnamePrev`` /
        ``vnameCurr`` without their ``_0`` / ``_1``; one observation variable per
        ``<ObsVar>``, then one per ``fullyObs`` variable the ``<ObsFunction>`` does not
        reveal (:func:`fold_unrevealed`, listed in ``metadata["folded_into_observations"]``);
        the spaces of a ``pomdpc-names:`` description when the file has one.

    Raises
    ------
    ModelFileError
        At the line of the offending element: malformed XML, a file that is not XML or
        declares entities, unknown variables or values, tables of the wrong length, non-TBL
        parameters, a row or initial belief that is not a distribution (beyond
        ``TOLERANCES.typed``), a missing file.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "one.pomdpx"
    >>> _ = path.write_text('''<?xml version="1.0"?><pomdpx version="1.0">
    ... <Discount>0.9</Discount><Variable>
    ... <StateVar vnamePrev="x_0" vnameCurr="x_1"><ValueEnum>a b</ValueEnum></StateVar>
    ... <ObsVar vname="z"><NumValues>2</NumValues></ObsVar>
    ... <ActionVar vname="act"><ValueEnum>go</ValueEnum></ActionVar>
    ... <RewardVar vname="r"/></Variable>
    ... <InitialStateBelief><CondProb><Var>x_0</Var><Parent>null</Parent>
    ... <Parameter><Entry><Instance>-</Instance><ProbTable>uniform</ProbTable></Entry>
    ... </Parameter></CondProb></InitialStateBelief>
    ... <StateTransitionFunction><CondProb><Var>x_1</Var><Parent>x_0</Parent><Parameter>
    ... <Entry><Instance>- -</Instance><ProbTable>identity</ProbTable></Entry></Parameter>
    ... </CondProb></StateTransitionFunction>
    ... <ObsFunction><CondProb><Var>z</Var><Parent>x_1</Parent><Parameter>
    ... <Entry><Instance>* -</Instance><ProbTable>0.5 0.5</ProbTable></Entry></Parameter>
    ... </CondProb></ObsFunction>
    ... <RewardFunction><Func><Var>r</Var><Parent>x_0</Parent><Parameter>
    ... <Entry><Instance>b</Instance><ValueTable>1</ValueTable></Entry></Parameter>
    ... </Func></RewardFunction></pomdpx>''')
    >>> m = read(path)
    >>> m.states.names(), m.observations.names(), m.R.ravel().tolist()
    (['a', 'b'], ['o0', 'o1'], [0.0, 1.0])
    """
    file = Path(path)
    reader = PomdpxReader(parse_text(read_file_bytes(file), str(file)), str(file))
    reader.read_header()
    arrays = build_arrays(reader)
    states = FactoredSpace(
        Variable(_stem(prev.name, curr.name), tuple(prev.values), prev.observed)
        for prev, curr in reader.state_vars
    )
    observations = (
        FactoredSpace(Variable(o.name, tuple(o.values)) for o in reader.obs_vars)
        if reader.obs_vars
        else FactoredSpace.flat(["none"], "observation")
    )
    actions = FactoredSpace.flat(reader.action.values, reader.action.name)
    spaces = {"states": states, "actions": actions, "observations": observations}
    sense = "reward"
    description = reader.root.child("Description")
    header = _HEADER.search(description.text) if description is not None else None
    if header is not None:
        restored, problem = _restore(header.group(1), spaces)
        if problem is None:
            spaces.update({k: v for k, v in restored.items() if k in spaces})
            sense = restored.get("sense", sense)
        else:
            reader.warn(f"ignored the '{NAMES_HEADER}' description: {problem}", description)
    for warning in reader.warnings:
        warnings.warn(warning, stacklevel=2)
    model = Model(
        states=spaces["states"],
        actions=spaces["actions"],
        observations=spaces["observations"],
        T=arrays["T"],
        O=arrays["O"],
        R=arrays["R"],
        b0=arrays["b0"],
        discount=reader.discount,
        sense=sense,  # type: ignore[arg-type]
        name=file.stem,
        metadata={
            "source": str(file),
            "format": "pomdpx",
            "warnings": [w.format() for w in reader.warnings],
        },
    )
    folded = fold_unrevealed(model, replace_placeholder=not reader.obs_vars)
    if folded:
        model.metadata["folded_into_observations"] = folded
    _refuse_joint_errors(model, reader)
    return model


#: The section of a POMDPX file each table of the joint model is built from.
SECTION_OF_TABLE = {"T": "StateTransitionFunction", "O": "ObsFunction", "b0": "InitialStateBelief"}


def _refuse_joint_errors(model: Model, reader: PomdpxReader) -> None:
    """Apply the one checker to the joint model, as every reader does (issue 11).

    Each factor's rows are checked where they are written; the product of several factors
    each within ``TOLERANCES.typed`` of 1 may still drift further, and this is where that (or
    any other checker error) is refused, at the section the table comes from. Rows no Entry
    gives (SARSOP's "missing transitions") stay the reader's warning.
    """
    bad = errors(check_model(model, TOLERANCES.typed, reachability=False, empty_rows="warning"))
    if not bad:
        return
    section = reader.root.child(SECTION_OF_TABLE.get(bad[0].table or "", "")) or reader.root
    more = f" (and {len(bad) - 1} more errors)" if len(bad) > 1 else ""
    raise reader.error(bad[0].message + more, section)


def fold_unrevealed(model: Model, replace_placeholder: bool = False) -> list[str]:
    """Make ``O`` reveal every observed state variable, adding it to the observations.

    SARSOP's agent sees the next value ``x'`` of a ``fullyObs`` variable with every
    observation ``z``; the flat model gets the same information when its observation is the
    pair ``(z, x')``: a new last observation variable, so observation ``k`` becomes
    ``k * |X| + x'``. Variables ``O`` already reveals (files we wrote from a compiled
    scenario) are left alone, so those models read back unchanged. Changes ``model`` in
    place; the check is :func:`compiler.ir.check.unrevealed_observed`.

    Parameters
    ----------
    model : Model
        Its ``observed`` state variables are the file's ``fullyObs`` ones.
    replace_placeholder : bool
        The file has no ``<ObsVar>``: the one-value ``none`` observation is dropped and the
        folded variables are the whole observation.

    Returns
    -------
    list of str
        The state variables folded in, in declaration order.

    Examples
    --------
    >>> import numpy as np
    >>> S = FactoredSpace([Variable("door", ("open", "shut"), observed=True)])
    >>> A = FactoredSpace.flat(["go"], "action"); Z = FactoredSpace.flat(["beep"], "obs")
    >>> m = Model(S, A, Z, [np.eye(2)], [np.ones((2, 1))], np.zeros((2, 1)), [1.0, 0], 0.9)
    >>> fold_unrevealed(m), m.observations.names(), m.O[0].toarray().tolist()
    (['door'], ['beep|open', 'beep|shut'], [[1.0, 0.0], [0.0, 1.0]])
    """
    folded: list[str] = []
    while (found := unrevealed_observed(model)) is not None:
        name = found[0]
        position = model.states.position(name)
        variable = model.states.variables[position]
        stride = int(model.states.strides[position])
        value_of_state = (np.arange(model.num_states) // stride) % variable.size
        kept = [] if replace_placeholder and not folded else list(model.observations.variables)
        taken = {v.name for v in kept}
        seen_name, copies = name, 1
        while seen_name in taken:  # an <ObsVar> may already carry the state variable's name
            seen_name, copies = f"{name}_seen" + (str(copies) if copies > 1 else ""), copies + 1
        seen = Variable(seen_name, variable.values)
        model.observations = FactoredSpace([*kept, seen])
        model.O = [_with_seen_value(o, value_of_state, variable.size) for o in model.O]
        folded.append(name)
    return folded


def _with_seen_value(matrix: sp.csr_matrix, value_of_state: np.ndarray, size: int) -> sp.csr_matrix:
    """``O'[s', z * size + x(s')] = O[s', z]``: the observation extended by the seen value."""
    rows = np.repeat(np.arange(matrix.shape[0]), np.diff(matrix.indptr))
    # within a row x(s') is fixed, so the new columns stay sorted: still canonical CSR
    columns = matrix.indices.astype(np.int64) * size + value_of_state[rows]
    return sp.csr_matrix(
        (matrix.data, columns, matrix.indptr), shape=(matrix.shape[0], matrix.shape[1] * size)
    )


def _stem(prev: str, curr: str) -> str:
    """``robot_0`` / ``robot_1`` -> ``robot``; other naming schemes keep ``vnameCurr``."""
    if prev.endswith("_0") and curr.endswith("_1") and prev[:-2] == curr[:-2] and prev[:-2]:
        return prev[:-2]
    return curr


def _restore(payload: str, spaces: dict[str, FactoredSpace]) -> tuple[dict[str, Any], str | None]:
    try:
        data = json.loads(payload)
        restored: dict[str, Any] = {
            key: FactoredSpace.from_json(data[key]) for key in spaces if key in data
        }
    except (ValueError, KeyError, TypeError) as exc:
        return {}, f"it is not valid ({exc})"
    for key, space in restored.items():
        if space.size != spaces[key].size:
            return {}, f"it has {space.size} {key}, the file declares {spaces[key].size}"
    expected = written_spaces(restored, data.get("layout", {}))
    for key, space in expected.items():
        if key in spaces and [v.values for v in space.variables] != [
            v.values for v in spaces[key].variables
        ]:
            return {}, f"its {key} do not match the values declared in the file"
    if data.get("sense") in ("reward", "cost"):
        restored["sense"] = data["sense"]
    return restored, None


def write(model: Model, path: str | os.PathLike[str]) -> None:
    """Write ``model`` as POMDPX, factored where its dynamics factor, atomically.

    Parameters
    ----------
    model : Model
        A model with a discount below 1 and finite, non-negative probabilities.
    path : path-like
        The output file.

    Raises
    ------
    ValidationError
        If the discount is 1 or more (SARSOP aborts and the POMDPX schema forbids it), or
        the model holds values no file can (NaN, negative probabilities).
    """
    if not model.discount < 1.0:
        raise ValidationError(
            f"POMDPX needs a discount below 1, the model has {model.discount!r}",
            hint="SARSOP aborts on discount >= 1 and the POMDPX schema forbids it; "
            "write .pomdp instead or lower the discount",
        )
    write_pomdpx(model, path)


__all__ = ["read", "write", "NAMES_HEADER"]
