"""Random statement sequences (wildcards, rows, matrices, uniform, identity, reset, rewards of
every specificity, in any order) read the same as a naive dense interpreter applies them."""

import tempfile
import warnings
from pathlib import Path

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from compiler.formats.cassandra.file import read
from tests.compiler.formats.cassandra.test_benchmarks import naive_interpretation

PROBABILITIES = st.sampled_from(["0", "0.25", "0.5", "1", "0.125"])
REWARDS = st.sampled_from(["0", "1", "-2.5", "10", "3e-1"])


def row(draw, n):
    weights = np.array(draw(st.lists(st.integers(0, 4), min_size=n, max_size=n)), dtype=float)
    weights[draw(st.integers(0, n - 1))] += 1
    return " ".join(repr(w) for w in (weights / weights.sum()).tolist())


def ref(draw, names):
    return draw(st.sampled_from([*names, "*", *map(str, range(len(names)))]))


@st.composite
def statements(draw):
    """A valid ``.pomdp`` text whose statements overwrite each other in random ways."""
    S = [f"s{k}" if draw(st.booleans()) else f"n{k}" for k in range(draw(st.integers(1, 3)))]
    A = [f"act{k}" for k in range(draw(st.integers(1, 2)))]
    Z = [f"z{k}" for k in range(draw(st.integers(1, 3)))]
    lines = [f"discount: 0.9\nstates: {' '.join(S)}\nactions: {' '.join(A)}"]
    lines.append(f"observations: {' '.join(Z)}\nstart: {row(draw, len(S))}")
    lines += ["T: * uniform", "O: * uniform"]
    for _ in range(draw(st.integers(0, 14))):
        kind = draw(st.sampled_from(["T", "O", "R"]))
        cols = S if kind == "T" else Z
        a, s = ref(draw, A), ref(draw, S)
        form = draw(st.integers(0, 3))
        if kind == "R":
            if form == 0:
                text = f"R: {a} : {s} : {ref(draw, S)} : {ref(draw, Z)} {draw(REWARDS)}"
            elif form == 1:
                values = " ".join(draw(REWARDS) for _ in Z)
                text = f"R: {a} : {s} : {ref(draw, S)} {values}"
            else:
                values = " ".join(draw(REWARDS) for _ in range(len(S) * len(Z)))
                text = f"R: {a} : {s} {values}"
        elif form == 0:
            text = f"{kind}: {a} : {s} : {ref(draw, cols)} {draw(PROBABILITIES)}"
        elif form == 1:
            modes = ["row", "uniform"] + (["reset"] if kind == "T" else [])
            mode = draw(st.sampled_from(modes))
            text = f"{kind}: {a} : {s} " + (row(draw, len(cols)) if mode == "row" else mode)
        else:
            modes = ["matrix", "uniform"] + (["identity"] if kind == "T" else [])
            mode = draw(st.sampled_from(modes))
            matrix = "\n".join(row(draw, len(cols)) for _ in S)
            text = f"{kind}: {a}\n" + (matrix if mode == "matrix" else mode)
        lines.append(text)
    text = "\n".join(lines) + "\n"
    # repair the rows the random entries left unnormalised, so the file is valid
    T, O, _, _ = naive_interpretation(text)
    for kind, table, cols in (("T", T, S), ("O", O, Z)):
        for a, s in zip(*np.nonzero(np.abs(table.sum(axis=2) - 1.0) > 1e-9), strict=True):
            text += f"{kind}: {A[a]} : {S[s]} {' '.join(['0'] * (len(cols) - 1) + ['1'])}\n"
    return text


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(statements())
def test_reader_applies_statements_like_a_naive_interpreter(text):
    T, O, R, b0 = naive_interpretation(text)
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "random.pomdp"
        path.write_text(text)
        with warnings.catch_warnings():
            warnings.simplefilter("error")  # a valid file: no warning either
            model = read(path)
    assert np.array_equal(np.array([t.toarray() for t in model.T]), T)
    assert np.array_equal(np.array([o.toarray() for o in model.O]), O)
    assert np.allclose(model.R, R, rtol=1e-12, atol=1e-12)
    assert np.allclose(model.b0, b0, rtol=0, atol=1e-15)
