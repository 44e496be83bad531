"""Every benchmark ``.pomdp`` / ``.POMDP`` file in ../shared loads, agrees with a naive dense
interpreter of the grammar, matches the sizes SOURCES.md lists, and round-trips through
``.npz`` and our writer."""

import functools
import re
import warnings

import numpy as np
import pytest

from compiler.formats.cassandra.file import read, write
from compiler.ir.model import Model
from tests.conftest import BENCHMARK_MODELS, needs_shared, shared_models

FILES = shared_models("*.pomdp") + shared_models("*.POMDP")

#: files with known quirks -> what their warning says (REFERENCE.md, SOURCES.md)
QUIRKS = {
    "4x4.95.POMDP": "the start belief sums to 1.000005",
    "4x5x2.95.POMDP": "the start belief sums to 1.000008",
    "TagAvoid.pomdp": "the start belief sums to 0.99999946",
    "bridge-repair.POMDP": "discount 1.0",
    "concert.POMDP": "discount 1.0",
    "mini-hall2.pomdp": "1 state(s) have no outgoing transitions (empty T rows): 's12'",
}
#: SOURCES.md lists |O| = 7 for parr95, but the file declares 6 observations (I A C D plus1
#: minus1): the table is wrong there, not the reader
SOURCES_ERRATA = {"parr95.95.POMDP": (7, 3, 6, 0.95)}
#: dense reference interpretation only where |A| |S|^2 |Z| stays small
NAIVE_LIMIT = 3_000_000


@functools.cache
def read_benchmark(path):
    """Each benchmark is read once per session (the tests below only look at it)."""
    return quietly_read(path)


def quietly_read(path):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        model = read(path)
    return model, [str(w.message) for w in caught]


def listed_sizes():
    """``{file: (|S|, |A|, |O|, discount)}`` from the SOURCES.md table."""
    sizes = {}
    row = re.compile(r"^\| `([^`]+)` \| (\d+) \| (\d+) \| (\d+) \| ([\d.]+) \|", re.MULTILINE)
    for match in row.finditer((BENCHMARK_MODELS / "SOURCES.md").read_text()):
        name, *numbers = match.groups()
        sizes[name] = (*map(int, numbers[:3]), float(numbers[3]))
    return sizes | SOURCES_ERRATA


@needs_shared
@pytest.mark.parametrize("path", FILES, ids=[p.name for p in FILES])
def test_benchmark_loads_with_listed_sizes_and_stochastic_rows(path):
    model, messages = read_benchmark(path)
    n_s, n_a, n_z, discount = listed_sizes()[path.name]
    assert (model.num_states, model.num_actions, model.num_observations) == (n_s, n_a, n_z)
    assert model.discount == discount
    assert abs(model.b0.sum() - 1.0) < 1e-9
    for matrix in model.T + model.O:
        sums = np.asarray(matrix.sum(axis=1)).ravel()
        empty = sums == 0
        assert np.allclose(sums[~empty], 1.0, atol=1e-5)
        assert not empty.any() or path.name == "mini-hall2.pomdp"
    if path.name in QUIRKS:
        assert len(messages) == 1 and QUIRKS[path.name] in messages[0]
        assert model.metadata["warnings"] == messages
        assert messages[0].startswith(f"{path}:")
    else:
        assert messages == []


@needs_shared
@pytest.mark.parametrize("path", FILES, ids=[p.name for p in FILES])
def test_benchmark_round_trips_through_npz_and_pomdp(path, tmp_path):
    model, _ = read_benchmark(path)
    model.save(tmp_path / "m.npz")
    write(Model.load(tmp_path / "m.npz"), tmp_path / "m.pomdp")
    again, messages = quietly_read(tmp_path / "m.pomdp")
    assert again.allclose(model, rtol=0.0, atol=0.0)
    assert (again.states, again.actions, again.observations) == (
        model.states,
        model.actions,
        model.observations,
    )
    assert again.sense == model.sense
    # only the quirks our canonical form still carries come back
    assert len(messages) == (
        path.name in ("bridge-repair.POMDP", "concert.POMDP", "mini-hall2.pomdp")
    )


SMALL = [
    p
    for p in FILES
    if p.stat().st_size < 1_500_000
    and np.prod(listed_sizes()[p.name][:3], dtype=float) * listed_sizes()[p.name][0] < NAIVE_LIMIT
]


@needs_shared
@pytest.mark.parametrize("path", SMALL, ids=[p.name for p in SMALL])
def test_benchmark_agrees_with_a_naive_dense_interpreter(path):
    model, _ = read_benchmark(path)
    T, O, R, b0 = naive_interpretation(path.read_text())
    assert np.allclose(np.array([t.toarray() for t in model.T]), T, rtol=0, atol=0)
    assert np.allclose(np.array([o.toarray() for o in model.O]), O, rtol=0, atol=0)
    # the reader keeps R(s, a) exactly where no finer reward applies, the naive sum multiplies
    # by the row mass (1 within the 1e-5 tolerance of the format)
    assert np.allclose(model.R, R, rtol=2e-5, atol=1e-9)
    assert np.allclose(model.b0, b0 / b0.sum(), rtol=0, atol=1e-9)


def naive_interpretation(text):
    """Apply each statement of a ``.pomdp`` text, in order, to dense arrays (tests only)."""
    tokens = re.findall(r"[^\s:*]+|[:*]", re.sub(r"#[^\n]*", "", text))
    tokens.append("<end>")
    names, i, sense = {}, 0, "reward"
    while tokens[i] in ("discount", "values", "states", "actions", "observations"):
        key, i = tokens[i], i + 2
        if key in ("discount", "values"):
            sense = tokens[i] if key == "values" else sense
            i += 1
            continue
        if tokens[i].isdigit():
            names[key], i = [str(k) for k in range(int(tokens[i]))], i + 1
            continue
        start = i
        while tokens[i] not in (
            "discount",
            "values",
            "states",
            "actions",
            "observations",
            "start",
            "T",
            "O",
            "R",
            "<end>",
        ):
            i += 1
        names[key] = tokens[start:i]
    n_s, n_a, n_z = (len(names[k]) for k in ("states", "actions", "observations"))
    T, O = np.zeros((n_a, n_s, n_s)), np.zeros((n_a, n_s, n_z))
    R4, b0 = np.zeros((n_a, n_s, n_s, n_z)), np.full(n_s, 1.0 / n_s)

    def index(token, key):
        if token == "*":
            return slice(None)
        return int(token) if token.isdigit() else names[key].index(token)

    while tokens[i] != "<end>":
        kind, i = tokens[i], i + 1
        if kind == "start":
            if tokens[i] in ("include", "exclude"):
                mode, i, chosen = tokens[i], i + 2, np.zeros(n_s, dtype=bool)
                while tokens[i] not in ("T", "O", "R", "<end>"):
                    chosen[index(tokens[i], "states")], i = True, i + 1
                chosen = chosen if mode == "include" else ~chosen
                b0 = chosen / chosen.sum()
            elif tokens[i + 1] == "uniform":
                i += 2
            else:
                b0, i = np.array(tokens[i + 1 : i + 1 + n_s], dtype=float), i + 1 + n_s
            continue
        keys = {
            "T": ["actions", "states", "states"],
            "O": ["actions", "states", "observations"],
            "R": ["actions", "states", "states", "observations"],
        }[kind]
        refs = []
        while tokens[i] == ":":
            refs.append(index(tokens[i + 1], keys[len(refs)]))
            i += 2
        end = i
        while tokens[end] not in ("T", "O", "R", "<end>"):
            end += 1
        payload, i = tokens[i:end], end
        table = {"T": T, "O": O, "R": R4}[kind]
        if payload == ["uniform"]:
            table[tuple(refs)] = 1.0 / table.shape[-1]
        elif payload == ["identity"]:
            table[refs[0]] = np.eye(n_s)
        elif payload == ["reset"]:
            table[tuple(refs)] = b0
        else:
            # the payload fills the dimensions the references leave open (a row, a matrix)
            trailing = table.shape[len(refs) :]
            table[tuple(refs)] = np.array(payload, dtype=float).reshape(trailing)
    R = np.einsum("ast,atz,astz->sa", T, O, R4)
    return T, O, (-R if sense == "cost" else R), b0
