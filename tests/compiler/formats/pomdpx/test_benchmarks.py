"""The benchmark ``.pomdpx`` files read, agree with their ``.pomdp`` twins, and every benchmark
goes ``.pomdp``/``.pomdpx`` -> Model -> POMDPX -> Model unchanged (our output checked against
SARSOP's XSD)."""

import os
import warnings

import numpy as np
import pytest

from compiler.cli import main
from compiler.errors import ValidationError
from compiler.formats.cassandra import file as cassandra
from compiler.formats.pomdpx import file as pomdpx
from compiler.ir.check import TOLERANCES, check_model, errors, load_npz, unrevealed_observed
from tests.compiler.formats.cassandra.test_benchmarks import listed_sizes
from tests.compiler.formats.pomdpx.test_roundtrip import schema
from tests.conftest import BENCHMARK_MODELS, needs_shared, shared_models

HUGE = "RockSample_11_11.pomdpx"
PX_FILES = [p for p in shared_models("*.pomdpx") if p.name != HUGE]
#: state variables SARSOP's examples declare fullyObs (MOMDPs); neither file's obs_sensor
#: reveals the robot, so the reader folds it into the observations
OBSERVED = {"TagAvoid.pomdpx": ["robot"], "RockSample_7_8.pomdpx": ["robot"]}
#: twins whose flat orders correspond (the others are MOMDP re-encodings of the model)
TWINS = ["Tiger", "Hallway", "Hallway2"]
#: the writer refuses these (SARSOP would too): discount 1.0, a state without transitions
REFUSED = {"bridge-repair.POMDP", "concert.POMDP", "mini-hall2.pomdp"}
#: xmlschema needs seconds per MB: the schema is checked on outputs below this size
SCHEMA_BYTES = 400_000
#: flat joint models of 10^4 states write one Entry per non-zero; re-reading takes ~10 s
SLOW = {"RockSample_7_8.pomdp"}
ALL = sorted(shared_models("*.pomdp") + shared_models("*.POMDP") + PX_FILES)


def quietly(reader, path):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        model = reader(path)
    return model, [str(w.message) for w in caught]


@needs_shared
@pytest.mark.parametrize("path", PX_FILES, ids=[p.name for p in PX_FILES])
def test_benchmark_pomdpx_reads_with_listed_sizes(path):
    model, messages = quietly(pomdpx.read, path)
    n_s, n_a, n_z, discount = listed_sizes()[path.name]
    folded = OBSERVED.get(path.name, [])
    n_seen = int(np.prod([model.states.variable(name).size for name in folded]))
    assert (model.num_states, model.num_actions, model.num_observations) == (n_s, n_a, n_z * n_seen)
    assert model.discount == discount and messages == []
    assert model.observed_variables == folded
    assert model.metadata.get("folded_into_observations", []) == folded
    assert unrevealed_observed(model) is None
    for matrix in model.T + model.O:
        assert np.allclose(np.asarray(matrix.sum(axis=1)).ravel(), 1.0, atol=1e-5)
    assert model.b0.sum() == pytest.approx(1.0, abs=1e-9)


@needs_shared
@pytest.mark.parametrize("name", TWINS)
def test_pomdpx_twin_agrees_with_the_pomdp_file(name):
    flat, _ = quietly(cassandra.read, BENCHMARK_MODELS / f"{name}.pomdp")
    factored, _ = quietly(pomdpx.read, BENCHMARK_MODELS / f"{name}.pomdpx")
    assert factored.states.names() == flat.states.names()
    assert factored.actions.names() == flat.actions.names()
    assert factored.observations.names() == flat.observations.names()
    for mine, theirs in zip(factored.T + factored.O, flat.T + flat.O, strict=True):
        assert (mine != theirs).nnz == 0
    assert np.array_equal(factored.R, flat.R) and np.array_equal(factored.b0, flat.b0)


@needs_shared
@pytest.mark.parametrize("path", ALL, ids=[p.name for p in ALL])
def test_benchmark_round_trips_through_pomdpx(path, tmp_path):
    if path.name in SLOW:
        pytest.skip("a 12,545-state flat joint model takes ~10 s to re-read; run by hand")
    reader = pomdpx.read if path.suffix == ".pomdpx" else cassandra.read
    model, _ = quietly(reader, path)
    out = tmp_path / "m.pomdpx"
    if path.name in REFUSED:
        with pytest.raises(ValidationError):
            pomdpx.write(model, out)
        return
    pomdpx.write(model, out)
    assert out.read_bytes().startswith(b"<?xml")
    if out.stat().st_size < SCHEMA_BYTES:
        schema().validate(str(out))
    again, messages = quietly(pomdpx.read, out)
    assert messages == []
    assert again.allclose(model)
    assert (again.states, again.actions, again.observations) == (
        model.states,
        model.actions,
        model.observations,
    )


@needs_shared
@pytest.mark.skipif(
    not os.environ.get("POMDPC_SLOW_TESTS"),
    reason="RockSample_11_11.pomdpx (249,856 states) takes ~18 s and 0.65 GB to read "
    "(SARSOP: 36 s, 1.8 GB); set POMDPC_SLOW_TESTS=1 to run it",
)
def test_huge_rocksample_reads():
    model, messages = quietly(pomdpx.read, BENCHMARK_MODELS / HUGE)
    assert model.num_states == 249856 and model.observed_variables == ["robot"]
    assert messages == []


#: every benchmark file (issue 11): RockSample_11_11 only with POMDPC_SLOW_TESTS=1, as above
CHECKED = ALL + ([BENCHMARK_MODELS / HUGE] if os.environ.get("POMDPC_SLOW_TESTS") else [])
#: the checker's warnings each quirky file is allowed (TOLERANCES.typed forgives the start
#: beliefs of 4x4.95, 4x5x2.95 and TagAvoid, renormalised by the reader)
CHECKER_WARNINGS = {
    "bridge-repair.POMDP": {"discount"},
    "concert.POMDP": {"discount"},
    "mini-hall2.pomdp": {"empty-row"},
}


@needs_shared
@pytest.mark.parametrize("path", CHECKED, ids=[p.name for p in CHECKED])
def test_every_benchmark_passes_the_readers_check_and_loads_back_from_npz(path, tmp_path):
    """Each reader applies the one checker now; no documented quirk of a benchmark trips it,
    and a benchmark saved as ``.npz`` loads back through the checked ``.npz`` reader."""
    reader = pomdpx.read if path.suffix == ".pomdpx" else cassandra.read
    model, _ = quietly(reader, path)
    found = check_model(model, TOLERANCES.typed, reachability=False, empty_rows="warning")
    assert errors(found) == []
    assert {d.code for d in found} == CHECKER_WARNINGS.get(path.name, set())
    if model.num_states <= 20_000:  # RockSample_11_11's archive alone takes seconds
        model.save(tmp_path / "m.npz")
        assert load_npz(tmp_path / "m.npz").allclose(model)


@needs_shared
def test_mini_hall2_validates_with_exit_1_and_its_empty_row(capsys):
    """The documented quirk: the reader warns about the state without transitions, validate
    reports it as an error (exit 1), and neither is a refusal (exit 2)."""
    path = BENCHMARK_MODELS / "mini-hall2.pomdp"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert main(["validate", str(path)]) == 1
    out = capsys.readouterr().out
    assert "no outgoing transitions" in out
