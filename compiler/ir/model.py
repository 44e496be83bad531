"""The IR every tier reads and writes: :class:`Model`, a flat POMDP over factored spaces.

Axis conventions (fixed; every solver, exporter and the runtime relies on them):

- ``T[a]`` : ``scipy.sparse.csr_matrix`` of shape ``(|S|, |S'|)``, ``T[a][s, s'] = P(s' | s, a)``.
- ``O[a]`` : CSR of shape ``(|S'|, |O|)``, ``O[a][s', o] = P(o | s', a)`` (indexed by the
  *end* state, as in Cassandra's format).
- ``R``    : dense ``(|S|, |A|)``, the expected immediate **reward** ``R(s, a)`` to maximise.
  A model read from costs (``values: cost``) stores ``R = -cost`` and remembers
  ``sense = "cost"`` so writers can say where it came from. Rewards given per
  ``(s, a, s')`` or ``(s, a, s', o)`` are folded into ``R(s, a)`` with :func:`expected_reward`.
- ``b0``   : dense ``(|S|,)`` initial belief.
- ``reward_parts`` : optional ``{category: dense (|S|, |A|)}``, R split by what the reward is
  for (seed 002 V scores the waiter per category: reassurance, fetching, delivery), so a run
  can report reward per category. Their sum, taken in the mapping's order by
  :func:`sum_reward_parts`, is ``R`` (the checker, :mod:`compiler.ir.check`, holds it to the
  ``exact`` tolerance); compiled scenarios whose reward ops name a category have them (the ops
  that name none go to :data:`DEFAULT_REWARD_CATEGORY`), every other model has ``None`` and
  works as before. Exporters write the summed ``R``; ``.npz`` keeps the parts.

A model never holds a dense ``|S| x |S|`` matrix; at 10^5 states only the non-zeros exist.

Why this module is long: the IR and its one lossless file format belong together, and reading
an ``.npz`` safely (:func:`read_npz`, :func:`describe_content`: what a damaged or foreign file
is) is most of the length; about half of its lines are docstrings.

Examples
--------
>>> import numpy as np
>>> from compiler.ir.space import FactoredSpace
>>> S = FactoredSpace.flat(["ok", "leaking"])
>>> A = FactoredSpace.flat(["wait", "repair"], "action")
>>> Z = FactoredSpace.flat(["dry", "wet"], "observation")
>>> T = [np.array([[0.9, 0.1], [0.0, 1.0]]), np.array([[1.0, 0.0], [1.0, 0.0]])]
>>> O = [np.array([[0.8, 0.2], [0.3, 0.7]])] * 2
>>> R = np.array([[0.0, -5.0], [-10.0, -5.0]])
>>> m = Model(S, A, Z, T, O, R, b0=np.array([0.8, 0.2]), discount=0.95, name="valve")
>>> m.num_states, m.num_actions, m.num_observations
(2, 2, 2)
>>> float(m.T[0][0, 1])
0.1
>>> parts = {"repair": np.array([[0.0, -5.0], [0.0, -5.0]]),
...          "damage": np.array([[0.0, 0.0], [-10.0, 0.0]])}
>>> split = Model(S, A, Z, T, O, R, b0=[0.8, 0.2], discount=0.95, reward_parts=parts)
>>> bool((sum_reward_parts(split.reward_parts) == split.R).all())
True
"""

from __future__ import annotations

import json
import os
import tokenize
import zipfile
import zlib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np
import scipy.sparse as sp

from compiler.atomic import atomic_path
from compiler.errors import Location, ModelFileError
from compiler.ir.limits import LimitError
from compiler.ir.space import FactoredSpace

FORMAT_VERSION = 1
Sense = Literal["reward", "cost"]
#: The first bytes of a zip archive (every ``.npz`` is one); ``PK\x05\x06`` starts an empty one.
ZIP_MAGIC = (b"PK\x03\x04", b"PK\x05\x06")
#: What a damaged ``.npz`` raises while numpy and zipfile read it (all mean "not our file");
#: numpy parses each member's ``.npy`` header with :func:`ast.literal_eval`, hence the
#: tokenizer's errors, and a damaged header may declare an absurd shape (Overflow, Memory).
NPZ_READ_ERRORS = (
    OSError,
    SyntaxError,
    tokenize.TokenError,
    OverflowError,
    MemoryError,
    EOFError,
    ValueError,
    KeyError,
    TypeError,
    NotImplementedError,
    zipfile.BadZipFile,
    zlib.error,
)
#: The category of the reward ops that name none, in a model whose other reward ops do.
DEFAULT_REWARD_CATEGORY = "other"
#: The ``format`` field of the JSON header of each kind of pomdpc ``.npz`` file.
NPZ_KINDS = {"pomdpc-model": "pomdpc model", "pomdpc-policy": "pomdpc policy"}


def describe_content(data: bytes) -> str:
    r"""What a file's bytes look like, for the errors that say what a file is not.

    Parameters
    ----------
    data : bytes
        The file's content (its first few KiB are enough).

    Returns
    -------
    str
        ``"an empty file"``, ``"a blank file"``, ``"a zip archive"``, ``"UTF-16 text"``,
        ``"UTF-32 text"``, ``"binary data"`` or ``"text"``.

    Examples
    --------
    >>> [describe_content(b) for b in (b"", b"PK\x03\x04..", b"\xff\xfea\x00", b"\x7fELF\x00")]
    ['an empty file', 'a zip archive', 'UTF-16 text', 'binary data']
    >>> describe_content("discount: 0.9".encode())
    'text'
    """
    if not data:
        return "an empty file"
    if not data.strip():
        return "a blank file"
    if data.startswith(ZIP_MAGIC):
        return "a zip archive"
    if data.startswith((b"\xff\xfe\x00\x00", b"\x00\x00\xfe\xff")):
        return "UTF-32 text"
    if data.startswith((b"\xff\xfe", b"\xfe\xff")):
        return "UTF-16 text"
    head = data[:4096]
    if b"\x00" in head:
        return "binary data"
    try:
        head.decode("utf-8")
    except UnicodeDecodeError as exc:
        if exc.start < len(head) - 3:  # not merely a character cut at the end of the sample
            return "binary data"
    return "text"


def read_npz(path: str | os.PathLike[str], kind: str) -> tuple[dict[str, Any], dict[str, Any]]:
    """The JSON header and every array of a pomdpc ``.npz`` file of ``kind``.

    Reads everything at once, so a damaged archive fails here with one located error rather
    than later with ``zipfile.BadZipFile`` or ``zlib.error`` while an array is used.

    Parameters
    ----------
    path : path-like
    kind : {"pomdpc-model", "pomdpc-policy"}
        The ``format`` the header must declare (:data:`NPZ_KINDS`).

    Returns
    -------
    (dict, dict)
        The header and ``{name: array}``.

    Raises
    ------
    ModelFileError
        ``FILE: error: not a pomdpc model file (...)`` saying what the file is instead: missing,
        empty, text, a damaged zip archive, a ``.npz`` without pomdpc's header, the other kind.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "m.npz"
    >>> _ = path.write_text("states: 2")
    >>> read_npz(path, "pomdpc-model")
    Traceback (most recent call last):
    ...
    compiler.errors.ModelFileError: ...m.npz: error: not a pomdpc model file (it is text, \
not a .npz zip archive)
    """
    file, what = Path(path), NPZ_KINDS[kind]
    where = Location(str(file))
    try:
        with open(file, "rb") as handle:
            head = handle.read(4096)
    except FileNotFoundError:
        raise ModelFileError("no such file", where) from None
    except OSError as exc:
        raise ModelFileError(f"cannot read the file: {exc.strerror}", where) from None
    if not head.startswith(ZIP_MAGIC):
        content = describe_content(head)
        raise ModelFileError(f"not a {what} file (it is {content}, not a .npz zip archive)", where)
    try:
        with np.load(file, allow_pickle=False) as archive:
            arrays = {name: archive[name] for name in archive.files}
        header = json.loads(bytes(np.asarray(arrays["header"], dtype=np.uint8)).decode("utf-8"))
    except KeyError:
        raise ModelFileError(
            f"not a {what} file (a zip archive without its header)", where
        ) from None
    except NPZ_READ_ERRORS as exc:
        raise ModelFileError(f"not a {what} file (a damaged .npz: {exc})", where) from None
    found = header.get("format") if isinstance(header, dict) else None
    if found != kind:
        other = f"it is a {NPZ_KINDS[found]} file" if found in NPZ_KINDS else "no pomdpc header"
        raise ModelFileError(f"not a {what} file ({other})", where)
    return header, arrays


def _as_csr(matrix: Any, shape: tuple[int, int], what: str) -> sp.csr_matrix:
    csr = sp.csr_matrix(matrix, dtype=np.float64)
    if csr.shape != shape:
        raise ValueError(f"{what} has shape {csr.shape}, expected {shape}")
    csr.sum_duplicates()
    csr.eliminate_zeros()
    csr.sort_indices()
    return csr


@dataclass
class Model:
    """A flat POMDP whose state, action and observation spaces may be factored.

    Parameters
    ----------
    states, actions, observations : FactoredSpace
        The named spaces; flat models use one-variable spaces.
    T : sequence of sparse or dense matrices
        ``T[a]`` of shape ``(|S|, |S|)``; converted to sorted CSR without explicit zeros.
    O : sequence of sparse or dense matrices
        ``O[a]`` of shape ``(|S|, |O|)``, indexed by the end state.
    R : array_like
        ``(|S|, |A|)`` expected immediate rewards.
    b0 : array_like
        Initial belief over states.
    discount : float
        Discount factor in ``(0, 1]``.
    sense : {"reward", "cost"}
        How the source stated R; ``R`` itself is always a reward (see module docstring).
    labels : mapping str -> bool array
        Atomic propositions over states (for LTL specifications and PDDL goals).
    name : str
        Model name (file stem of exports).
    provenance : list of dict
        JSON-ready records of the ops that built the model (written by the compiler).
    metadata : dict
        Free JSON-ready information (source file, reader warnings, ...).
    reward_parts : mapping str -> array_like, optional
        R per reward category, each ``(|S|, |A|)``, summing to ``R`` (module docstring);
        ``None`` (or empty) for a model without categories.
    """

    states: FactoredSpace
    actions: FactoredSpace
    observations: FactoredSpace
    T: list[sp.csr_matrix]
    O: list[sp.csr_matrix]
    R: np.ndarray
    b0: np.ndarray
    discount: float
    sense: Sense = "reward"
    labels: dict[str, np.ndarray] = field(default_factory=dict)
    name: str = "model"
    provenance: list[dict[str, Any]] = field(default_factory=list)
    metadata: dict[str, Any] = field(default_factory=dict)
    reward_parts: dict[str, np.ndarray] | None = None

    def __post_init__(self) -> None:
        n_s, n_a, n_o = self.states.size, self.actions.size, self.observations.size
        if len(self.T) != n_a or len(self.O) != n_a:
            raise ValueError(
                f"expected {n_a} transition and observation matrices, "
                f"got {len(self.T)} and {len(self.O)}"
            )
        self.T = [_as_csr(t, (n_s, n_s), f"T[{a}]") for a, t in enumerate(self.T)]
        self.O = [_as_csr(o, (n_s, n_o), f"O[{a}]") for a, o in enumerate(self.O)]
        self.R = np.array(self.R, dtype=np.float64).reshape(n_s, n_a)
        self.b0 = np.array(self.b0, dtype=np.float64).reshape(n_s)
        self.discount = float(self.discount)
        if self.sense not in ("reward", "cost"):
            raise ValueError(f"sense must be 'reward' or 'cost', not {self.sense!r}")
        self.labels = {
            str(k): np.asarray(v, dtype=bool).reshape(n_s) for k, v in self.labels.items()
        }
        if self.reward_parts is not None:
            parts = {
                str(k): np.array(v, dtype=np.float64).reshape(n_s, n_a)
                for k, v in self.reward_parts.items()
            }
            self.reward_parts = parts or None

    @property
    def reward_categories(self) -> list[str]:
        """The categories of :attr:`reward_parts`, in their order (empty without parts)."""
        return list(self.reward_parts or {})

    # -- sizes -----------------------------------------------------------------------
    @property
    def num_states(self) -> int:
        """|S|."""
        return self.states.size

    @property
    def num_actions(self) -> int:
        """|A|."""
        return self.actions.size

    @property
    def num_observations(self) -> int:
        """|O|."""
        return self.observations.size

    @property
    def nnz_T(self) -> int:
        """Stored non-zeros over all ``T[a]``."""
        return int(sum(t.nnz for t in self.T))

    @property
    def nnz_O(self) -> int:
        """Stored non-zeros over all ``O[a]``."""
        return int(sum(o.nnz for o in self.O))

    @property
    def observed_variables(self) -> list[str]:
        """Names of the state variables marked fully observed (mixed observability)."""
        return [v.name for v in self.states.variables if v.observed]

    def summary(self) -> dict[str, Any]:
        """Sizes and scalars as a JSON-ready dict (what ``pomdpc info --json`` prints)."""
        return {
            "name": self.name,
            "states": self.num_states,
            "actions": self.num_actions,
            "observations": self.num_observations,
            "discount": self.discount,
            "nnz_T": self.nnz_T,
            "nnz_O": self.nnz_O,
            "sense": self.sense,
            "state_variables": [v.name for v in self.states.variables],
            "observed_variables": self.observed_variables,
            "labels": sorted(self.labels),
            "reward_categories": self.reward_categories,
        }

    # -- equality (used by round-trip tests) -----------------------------------------
    def allclose(self, other: Model, *, rtol: float = 1e-12, atol: float = 1e-12) -> bool:
        """True if both models have equal spaces and numerically equal T, O, R, b0, discount."""
        if (self.states, self.actions, self.observations) != (
            other.states,
            other.actions,
            other.observations,
        ):
            return False
        for mine, theirs in zip(self.T + self.O, other.T + other.O, strict=True):
            diff = mine - theirs
            if diff.nnz and not np.allclose(diff.data, 0.0, atol=atol + rtol):
                return False
        return (
            np.allclose(self.R, other.R, rtol=rtol, atol=atol)
            and np.allclose(self.b0, other.b0, rtol=rtol, atol=atol)
            and np.isclose(self.discount, other.discount, rtol=rtol, atol=atol)
        )

    # -- persistence -----------------------------------------------------------------
    def save(self, path: str | os.PathLike[str]) -> None:
        """Write the model losslessly as ``.npz`` (arrays) with a JSON header, atomically."""
        arrays: dict[str, np.ndarray] = {"R": self.R, "b0": self.b0}
        for kind, mats in (("T", self.T), ("O", self.O)):
            for a, m in enumerate(mats):
                arrays[f"{kind}{a}_data"] = m.data
                arrays[f"{kind}{a}_indices"] = m.indices
                arrays[f"{kind}{a}_indptr"] = m.indptr
        label_names = sorted(self.labels)
        if label_names:
            arrays["labels"] = np.stack([self.labels[k] for k in label_names])
        for i, category in enumerate(self.reward_categories):
            arrays[f"R_part{i}"] = self.reward_parts[category]
        header = {
            "format": "pomdpc-model",
            "version": FORMAT_VERSION,
            "name": self.name,
            "discount": self.discount,
            "sense": self.sense,
            "states": self.states.to_json(),
            "actions": self.actions.to_json(),
            "observations": self.observations.to_json(),
            "labels": label_names,
            "reward_categories": self.reward_categories,
            "provenance": self.provenance,
            "metadata": self.metadata,
        }
        arrays["header"] = np.frombuffer(json.dumps(header).encode("utf-8"), dtype=np.uint8)
        with atomic_path(path) as tmp:
            with open(tmp, "wb") as handle:
                np.savez_compressed(handle, **arrays)

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> Model:
        """Read a model written by :meth:`save`.

        Only the file's structure is checked here (:func:`read_npz`, array shapes and CSR
        indices); whether its rows are distributions is :func:`compiler.ir.check.load_npz`'s
        check, which every reader of ``.npz`` models goes through.

        Parameters
        ----------
        path : path-like

        Returns
        -------
        Model

        Raises
        ------
        ModelFileError
            ``FILE: error: ...``: not a pomdpc model file, or a damaged one.

        Examples
        --------
        >>> import tempfile, pathlib
        >>> from compiler.ir.examples import tiger
        >>> path = pathlib.Path(tempfile.mkdtemp()) / "tiger.npz"
        >>> tiger().save(path)
        >>> bool(Model.load(path).allclose(tiger()))
        True
        >>> split = tiger()
        >>> split.reward_parts = {"doors": split.R.copy(), "other": 0 * split.R}
        >>> split.save(path)
        >>> Model.load(path).reward_categories
        ['doors', 'other']
        """
        header, data = read_npz(path, "pomdpc-model")
        try:
            return cls._from_arrays(header, data, Path(path).stem)
        except LimitError as exc:  # a space over max_states: not damaged, too large
            raise exc.located(Location(str(path))) from None
        except (KeyError, ValueError, TypeError, IndexError) as exc:
            problem = f"no array or field {exc}" if isinstance(exc, KeyError) else str(exc)
            raise ModelFileError(
                f"a damaged pomdpc model file ({problem})", Location(str(path))
            ) from None

    @classmethod
    def _from_arrays(cls, header: dict[str, Any], data: dict[str, Any], stem: str) -> Model:
        states = FactoredSpace.from_json(header["states"])
        actions = FactoredSpace.from_json(header["actions"], "action")
        observations = FactoredSpace.from_json(header["observations"], "observation")
        n_s, n_o = states.size, observations.size

        def csr(kind: str, a: int, cols: int) -> sp.csr_matrix:
            parts = [np.asarray(data[f"{kind}{a}_{p}"]) for p in ("data", "indices", "indptr")]
            matrix = sp.csr_matrix(tuple(parts), shape=(n_s, cols))
            matrix.check_format(full_check=True)  # out-of-range indices would crash later
            return matrix

        label_names = header.get("labels", [])
        label_array = data["labels"] if label_names else np.zeros((0, n_s), dtype=bool)
        categories = header.get("reward_categories", [])
        parts = {str(c): np.asarray(data[f"R_part{i}"]) for i, c in enumerate(categories)}
        return cls(
            states=states,
            actions=actions,
            observations=observations,
            T=[csr("T", a, n_s) for a in range(actions.size)],
            O=[csr("O", a, n_o) for a in range(actions.size)],
            R=np.asarray(data["R"], dtype=np.float64),
            b0=np.asarray(data["b0"], dtype=np.float64),
            discount=float(header["discount"]),
            sense=header.get("sense", "reward"),
            labels={k: label_array[i] for i, k in enumerate(label_names)},
            name=header.get("name", stem),
            provenance=header.get("provenance", []),
            metadata=header.get("metadata", {}),
            reward_parts=parts or None,
        )


def sum_reward_parts(parts: Mapping[str, np.ndarray]) -> np.ndarray:
    """The sum of reward parts, in the mapping's order (the one way ``R`` is made of them).

    Parameters
    ----------
    parts : mapping str -> ndarray
        ``{category: (|S|, |A|) rewards}``, not empty.

    Returns
    -------
    numpy.ndarray
        A new array.

    Examples
    --------
    >>> sum_reward_parts({"a": np.ones((1, 2)), "b": np.full((1, 2), 2.0)}).tolist()
    [[3.0, 3.0]]
    """
    arrays = iter(parts.values())
    total = np.array(next(arrays), dtype=np.float64)
    for part in arrays:
        total += part
    return total


def expected_reward(
    T: Sequence[sp.spmatrix],
    O: Sequence[sp.spmatrix] | None = None,
    R_sas: Sequence[Any] | None = None,
    R_saso: Sequence[Sequence[Any]] | None = None,
) -> np.ndarray:
    """Fold rewards that depend on the end state (and observation) into ``R(s, a)``.

    ``R(s,a) = sum_s' T[a][s,s'] R_sas[a][s,s']`` plus
    ``sum_s' T[a][s,s'] sum_o O[a][s',o] R_saso[a][o][s,s']``.

    Parameters
    ----------
    T : sequence of (|S|, |S|) matrices
    O : sequence of (|S|, |O|) matrices, needed with ``R_saso``
    R_sas : sequence of (|S|, |S|) matrices, optional
        Reward of each transition, per action.
    R_saso : sequence (per action) of sequences (per observation) of (|S|, |S|) matrices
        Reward of each transition and observation.

    Returns
    -------
    numpy.ndarray, shape (|S|, |A|)

    Examples
    --------
    >>> import numpy as np
    >>> T = [np.array([[0.5, 0.5], [0.0, 1.0]])]
    >>> expected_reward(T, R_sas=[np.array([[0.0, 10.0], [0.0, 2.0]])]).ravel().tolist()
    [5.0, 2.0]
    """
    n_s = T[0].shape[0]
    out = np.zeros((n_s, len(T)))
    for a, t in enumerate(T):
        t = sp.csr_matrix(t)
        if R_sas is not None:
            out[:, a] += np.asarray(t.multiply(sp.csr_matrix(R_sas[a])).sum(axis=1)).ravel()
        if R_saso is not None:
            if O is None:
                raise ValueError("R(s,a,s',o) needs the observation model O")
            o_a = sp.csr_matrix(O[a])
            for z, r in enumerate(R_saso[a]):
                weighted = t.multiply(sp.csr_matrix(r)) @ sp.diags(o_a[:, z].toarray().ravel())
                out[:, a] += np.asarray(weighted.sum(axis=1)).ravel()
    return out
