"""Property test (issue 11): a mutated model file is read into a valid model or refused with a
located error, never a traceback and never a model the checker fails.

Valid files: Tiger (``../shared``'s ``Tiger.pomdp`` and ``Tiger.pomdpx`` when present, else
``scenarios/tiger.yaml`` compiled and exported), and the waiter (``scenarios/waiter.yaml``
compiled once per session) exported as ``.pomdp``, ``.pomdpx`` and ``.npz``. Text files are
mutated by truncation, a changed number, a deleted line and two swapped tokens; the ``.npz``
by truncation, a changed byte, and in its arrays by a changed number, a deleted array and two
swapped arrays. Each mutant goes through :func:`compiler.io.load_model` (the reader its
extension names), which must either

- return a model that :func:`compiler.ir.check.check_model` finds no error in (warnings are
  fine; typed-in formats at ``TOLERANCES.typed``, with their empty-row quirk a warning as the
  readers accept it, ``.npz`` at ``TOLERANCES.exact``), or
- raise :class:`compiler.errors.PomdpcError` located in the mutated file.

Examples (:data:`EXAMPLES`, ``POMDPC_MUTATION_EXAMPLES`` to change it): 100 each for Tiger's
``.pomdp`` and ``.pomdpx`` and the waiter's ``.npz``, 50 for the waiter's 1 MB ``.pomdp``, 12 for
its 860 KB POMDPX (a read takes ~0.5 s): 362 in about 15 s.
"""

from __future__ import annotations

import io
import json
import os
import re
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from compiler.errors import PomdpcError
from compiler.io import load_model, save_model
from compiler.ir.check import TOLERANCES, TYPED_FORMATS, check_model, errors
from compiler.pipeline import compile_file
from tests.conftest import BENCHMARK_MODELS, PROJECT

EXAMPLES = int(os.environ.get("POMDPC_MUTATION_EXAMPLES", "100"))
#: examples per text file: the waiter's files are large (1 MB .pomdp read in ~75 ms, 860 KB
#: flat joint POMDPX in ~0.5 s), so they get fewer to keep the whole test near 15 s
TEXT_EXAMPLES = {
    "tiger.pomdp": EXAMPLES,
    "tiger.pomdpx": EXAMPLES,
    "waiter.pomdp": max(1, EXAMPLES // 2),
    "waiter.pomdpx": max(1, EXAMPLES // 8),
}
NUMBER = re.compile(rb"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
TOKEN = re.compile(rb"[^\s<>:\"']+")
LINE = re.compile(rb"[^\n]*\n?")
#: numbers a mutation writes in place of another: edge cases first, then any float's repr
ODD_NUMBERS = [
    b"0",
    b"1",
    b"-1",
    b"0.5",
    b"1.5",
    b"2",
    b"-0.0",
    b"1e308",
    b"1e-400",
    b"nan",
    b"inf",
    b"-inf",
    b"999999999999",
    b"0.3333",
    b"x",
    b"",
]
REPLACEMENT = st.sampled_from(ODD_NUMBERS) | st.floats().map(lambda f: repr(f).encode())


@dataclass(frozen=True)
class ValidFile:
    """A valid model file and where its numbers, tokens and lines are."""

    path: Path
    data: bytes
    numbers: list[tuple[int, int]]
    tokens: list[tuple[int, int]]
    lines: list[tuple[int, int]]

    @classmethod
    def of(cls, path: Path) -> ValidFile:
        data = path.read_bytes()

        def spans(pattern: re.Pattern[bytes]) -> list[tuple[int, int]]:
            return [m.span() for m in pattern.finditer(data) if m.end() > m.start()]

        return cls(path, data, spans(NUMBER), spans(TOKEN), spans(LINE))


@pytest.fixture(scope="session")
def valid_files(tmp_path_factory) -> dict[str, ValidFile]:
    """``{name: ValidFile}``: Tiger's and the waiter's files, each checked to load."""
    folder = tmp_path_factory.mktemp("valid")
    files: dict[str, Path] = {}
    tiger = None
    for suffix in (".pomdp", ".pomdpx"):
        shared = BENCHMARK_MODELS / f"Tiger{suffix}"
        if shared.is_file():
            files[f"tiger{suffix}"] = shared
        else:
            tiger = tiger or compile_file(PROJECT / "scenarios" / "tiger.yaml")
            save_model(tiger, folder / f"tiger{suffix}")
            files[f"tiger{suffix}"] = folder / f"tiger{suffix}"
    waiter = compile_file(PROJECT / "scenarios" / "waiter.yaml")
    for suffix in (".pomdp", ".pomdpx", ".npz"):
        save_model(waiter, folder / f"waiter{suffix}")
        files[f"waiter{suffix}"] = folder / f"waiter{suffix}"
    for path in files.values():
        assert_read_or_refused(path)  # the unmutated file must pass as well
    return {name: ValidFile.of(path) for name, path in files.items()}


def assert_read_or_refused(path: Path) -> None:
    """The property: a valid model, or a :class:`PomdpcError` located in ``path``."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            model = load_model(path)
    except PomdpcError as exc:
        assert exc.location is not None and exc.location.file == str(path), exc.format()
        return
    typed = path.suffix != ".npz" or model.metadata.get("format") in TYPED_FORMATS
    atol = TOLERANCES.typed if typed else TOLERANCES.exact
    found = check_model(model, atol, reachability=False, empty_rows="warning" if typed else "error")
    assert errors(found) == [], [d.message for d in errors(found)]


@st.composite
def text_mutant(draw, valid: ValidFile) -> bytes:
    """``valid``'s bytes truncated, with a number changed, a line deleted or tokens swapped."""
    data = valid.data
    kind = draw(st.sampled_from(["truncate", "number", "delete_line", "swap_tokens"]))
    if kind == "truncate":
        cut = draw(st.integers(0, len(data) - 1))
        return data[:cut]
    if kind == "number":
        start, end = draw(st.sampled_from(valid.numbers))
        return data[:start] + draw(REPLACEMENT) + data[end:]
    if kind == "delete_line":
        start, end = draw(st.sampled_from(valid.lines))
        return data[:start] + data[end:]
    first, second = sorted(draw(st.lists(st.sampled_from(valid.tokens), min_size=2, max_size=2)))
    if first[1] > second[0]:  # the same token twice: nothing to swap
        return data
    return (
        data[: first[0]]
        + data[second[0] : second[1]]
        + data[first[1] : second[0]]
        + data[first[0] : first[1]]
        + data[second[1] :]
    )


@st.composite
def npz_mutant(draw, valid: ValidFile) -> bytes:
    """``valid``'s archive cut or with a byte changed, or one of its arrays changed."""
    data = valid.data
    kind = draw(st.sampled_from(["truncate", "byte", "array_number", "drop_array", "swap"]))
    if kind == "truncate":
        return data[: draw(st.integers(0, len(data) - 1))]
    if kind == "byte":
        at = draw(st.integers(0, len(data) - 1))
        return data[:at] + bytes([draw(st.integers(0, 255))]) + data[at + 1 :]
    with np.load(io.BytesIO(data), allow_pickle=False) as archive:
        arrays = {name: archive[name] for name in archive.files}
    names = sorted(arrays)
    if kind == "drop_array":
        del arrays[draw(st.sampled_from(names))]
    elif kind == "swap":
        first, second = draw(st.lists(st.sampled_from(names), min_size=2, max_size=2))
        arrays[first], arrays[second] = arrays[second], arrays[first]
    else:
        name = draw(st.sampled_from(names))
        array = arrays[name].copy()
        if name == "header":  # a changed number in the JSON header
            text = bytes(array).decode("utf-8")
            header = json.loads(text)
            key = draw(st.sampled_from(["discount", "version", "states", "labels"]))
            header[key] = draw(st.sampled_from([0, 1, -1, 1.5, None, "x", [], 1e308]))
            array = np.frombuffer(json.dumps(header).encode("utf-8"), dtype=np.uint8)
        elif array.size:
            index = draw(st.integers(0, array.size - 1))
            flat = array.reshape(-1)
            if np.issubdtype(flat.dtype, np.integer):
                flat[index] = draw(st.integers(-3, int(flat.max(initial=0)) + 3))
            elif np.issubdtype(flat.dtype, np.floating):
                flat[index] = draw(st.sampled_from([0.0, 1.0, -0.5, 1.5, np.nan, np.inf]))
        arrays[name] = array
    buffer = io.BytesIO()
    np.savez(buffer, **arrays)
    return buffer.getvalue()


def run_property(valid: ValidFile, mutant: bytes, folder: Path) -> None:
    path = folder / f"mutant{valid.path.suffix}"
    path.write_bytes(mutant)
    assert_read_or_refused(path)


def property_settings(examples: int) -> settings:
    return settings(
        max_examples=examples,
        deadline=None,
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
        database=None,
    )


@pytest.fixture(scope="session")
def mutant_folder(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("mutants")


@pytest.mark.parametrize("name", sorted(TEXT_EXAMPLES))
def test_mutated_text_file_is_read_valid_or_refused_located(name, valid_files, mutant_folder):
    valid = valid_files[name]

    @property_settings(TEXT_EXAMPLES[name])
    @given(mutant=text_mutant(valid))
    def check(mutant: bytes) -> None:
        run_property(valid, mutant, mutant_folder)

    check()


def test_mutated_npz_is_read_valid_or_refused_located(valid_files, mutant_folder):
    valid = valid_files["waiter.npz"]

    @property_settings(EXAMPLES)
    @given(mutant=npz_mutant(valid))
    def check(mutant: bytes) -> None:
        run_property(valid, mutant, mutant_folder)

    check()
