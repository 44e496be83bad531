"""An independent reader (PyPI ``pomdp-toolkit``) parses our canonical ``.pomdp`` output and
finds the same T, O, R and start belief (formats.md section 1, "validate in tests")."""

import contextlib
import io
import warnings
from pathlib import Path

import numpy as np
import pytest

from compiler.formats.cassandra.file import read, write
from tests.compiler.formats.cassandra.test_benchmarks import listed_sizes
from tests.conftest import PROJECT, needs_shared, shared_models

#: pomdp-toolkit builds dense |S| x |A| x |S| x |Z| reward tables: small models only
DENSE_LIMIT = 2_000_000
SMALL = [
    p
    for p in shared_models("*.pomdp") + shared_models("*.POMDP")
    if p.name != "mini-hall2.pomdp"  # it (rightly) refuses the state without transitions
    and np.prod(listed_sizes()[p.name][:3], dtype=float) * listed_sizes()[p.name][0] < DENSE_LIMIT
]
SCENARIOS = sorted((PROJECT / "scenarios").glob("*.yaml"))


def toolkit_arrays(path: Path):
    """T[a, s, s'], O[a, s', z], R(s, a), b0 as pomdp-toolkit reads them."""
    pomdp_toolkit = pytest.importorskip("pomdp_toolkit.parsers")
    with contextlib.redirect_stdout(io.StringIO()):  # it prints a note about CUDA
        parsed = pomdp_toolkit.POMDPParser.parse(str(path))
    T = np.asarray(parsed.transition_table)  # (s, a, s')
    O = np.asarray(parsed.observation_table)  # (s', a, z)
    R4 = np.asarray(parsed.immediate_reward_table)  # (s, a, s', z)
    R = np.einsum("sat,satz,taz->sa", T, R4, O)
    return T.transpose(1, 0, 2), O.transpose(1, 0, 2), R, np.asarray(parsed.start_probabilities)


def assert_same(model, path):
    T, O, R, b0 = toolkit_arrays(path)
    assert np.array_equal(T, np.array([t.toarray() for t in model.T]))
    assert np.array_equal(O, np.array([o.toarray() for o in model.O]))
    # the toolkit sums T O r; we keep R(s, a) = r where rows miss 1 by up to 1e-5 (aloha)
    assert np.allclose(R, model.R, rtol=2e-5, atol=1e-9)
    assert np.array_equal(b0, model.b0)


@needs_shared
@pytest.mark.parametrize("path", SMALL, ids=[p.name for p in SMALL])
def test_toolkit_reads_our_canonical_benchmark(path, tmp_path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        model = read(path)
    write(model, tmp_path / "canonical.pomdp")
    assert_same(model, tmp_path / "canonical.pomdp")


@pytest.mark.parametrize("path", SCENARIOS, ids=[p.name for p in SCENARIOS])
def test_toolkit_reads_our_canonical_scenario(path, tmp_path):
    from compiler.io import load_model

    model = load_model(path)
    write(model, tmp_path / "scenario.pomdp")
    assert_same(model, tmp_path / "scenario.pomdp")
