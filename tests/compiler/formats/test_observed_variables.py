"""One convention for fully observed variables: every reader returns models whose ``O`` reveals
each variable marked ``observed`` (docs/formats.md, "Fully observed variables")."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest
import scipy.sparse as sp

from compiler import compile_file
from compiler.errors import PomdpcWarning
from compiler.formats.cassandra import file as cassandra
from compiler.formats.pomdpx import file as pomdpx
from compiler.ir.check import unrevealed_observed
from compiler.ir.model import Model
from compiler.ir.space import FactoredSpace, Variable
from tests.compiler.formats.pomdpx.test_grammar import VALVE2

SCENARIOS = sorted((Path(__file__).resolve().parents[3] / "scenarios").glob("*.yaml"))


def read_quietly(reader, path: Path) -> tuple[Model, list[PomdpcWarning]]:  # noqa: ANN001
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        model = reader(path)
    return model, [w.message for w in caught if issubclass(w.category, PomdpcWarning)]


def valve2_file(tmp_path: Path, text: str = VALVE2) -> Path:
    path = tmp_path / "valve2.pomdpx"
    path.write_text(text)
    return path


def test_pomdpx_fully_observed_variable_is_folded_into_the_observations(tmp_path: Path) -> None:
    model, found = read_quietly(pomdpx.read, valve2_file(tmp_path))
    assert found == [] and unrevealed_observed(model) is None
    assert model.observed_variables == ["power"]
    Z = model.observations.index
    # O'(s', (z, power')) = O(s', z) on the end state's power, 0 on the other power value
    for a in range(model.num_actions):
        dense = model.O[a].toarray()
        for s, power in enumerate(model.states.decode(np.arange(4))[:, 0]):
            for sensor in ("dry", "wet"):
                other = "off" if power == 1 else "on"
                assert dense[s, Z(f"{sensor}|{other}")] == 0.0
        assert np.allclose(dense.sum(axis=1), 1.0)
    # the rest of the model is the file's
    assert model.b0.tolist() == [0.0, 0.0, 0.8, 0.2] and model.R[1, 1] == -15.0


def test_pomdpx_observation_already_named_like_the_variable_gets_a_seen_copy(
    tmp_path: Path,
) -> None:
    text = VALVE2.replace('vname="sensor"', 'vname="power"').replace(
        "<Var>sensor</Var>", "<Var>power</Var>"
    )
    model, _ = read_quietly(pomdpx.read, valve2_file(tmp_path, text))
    assert [v.name for v in model.observations.variables] == ["power", "power_seen"]
    assert unrevealed_observed(model) is None


def test_pomdpx_without_observations_observes_exactly_the_fully_observed_variable(
    tmp_path: Path,
) -> None:
    start, end = VALVE2.index("<ObsFunction>"), VALVE2.index("</ObsFunction>")
    text = VALVE2[:start] + VALVE2[end + len("</ObsFunction>") :]
    text = text.replace('<ObsVar vname="sensor"><ValueEnum>dry wet</ValueEnum></ObsVar>', "")
    model, _ = read_quietly(pomdpx.read, valve2_file(tmp_path, text))
    assert model.observations == FactoredSpace([Variable("power", ("off", "on"))])
    power = model.states.decode(np.arange(4))[:, 0]
    for matrix in model.O:
        assert matrix.toarray().tolist() == np.eye(2)[power].tolist()


def test_pomdpx_variable_the_observations_already_reveal_is_kept_as_it_is(
    tmp_path: Path,
) -> None:
    gauge = '<ObsVar vname="gauge"><ValueEnum>off on</ValueEnum></ObsVar><ActionVar vname="act">'
    reveal = (
        "<ObsFunction><CondProb><Var>gauge</Var><Parent>power_1</Parent><Parameter>"
        "<Entry><Instance>- -</Instance><ProbTable>identity</ProbTable></Entry>"
        "</Parameter></CondProb>"
    )
    text = VALVE2.replace('<ActionVar vname="act">', gauge).replace("<ObsFunction>", reveal)
    model, _ = read_quietly(pomdpx.read, valve2_file(tmp_path, text))
    assert [v.name for v in model.observations.variables] == ["sensor", "gauge"]
    assert "folded_into_observations" not in model.metadata
    assert model.observed_variables == ["power"] and unrevealed_observed(model) is None


def hidden_but_marked() -> Model:
    """A model marking 'door' observed while its single observation says nothing."""
    states = FactoredSpace([Variable("door", ("open", "shut"), observed=True)])
    actions = FactoredSpace.flat(["go"], "action")
    beep = FactoredSpace.flat(["beep"], "observation")
    return Model(
        states, actions, beep, [np.eye(2)], [np.ones((2, 1))], np.zeros((2, 1)), [1, 0], 0.9
    )


def test_pomdp_mark_o_does_not_back_is_dropped_with_a_located_warning(tmp_path: Path) -> None:
    path = tmp_path / "door.pomdp"
    cassandra.write(hidden_but_marked(), path)
    assert '"observed":true' in path.read_text()
    model, found = read_quietly(cassandra.read, path)
    assert model.observed_variables == [] and unrevealed_observed(model) is None
    assert model.states.names() == ["open", "shut"]
    (warning,) = found
    assert warning.location.line == 2  # the '# pomdpc-names:' comment
    assert "marks 'door' observed, but under action 'go' observation 'beep'" in str(warning)
    assert model.metadata["warnings"] == [warning.format()]


def test_pomdp_mark_o_backs_is_kept(tmp_path: Path) -> None:
    model = hidden_but_marked()
    model.observations = FactoredSpace.flat(["saw_open", "saw_shut"], "observation")
    model.O = [sp.csr_matrix(np.eye(2))]
    path = tmp_path / "door.pomdp"
    cassandra.write(model, path)
    again, found = read_quietly(cassandra.read, path)
    assert found == [] and again.observed_variables == ["door"]
    assert again.states == model.states and again.allclose(model)


@pytest.mark.parametrize("path", SCENARIOS, ids=[p.name for p in SCENARIOS])
def test_our_exports_of_compiled_scenarios_read_back_identical(path: Path, tmp_path: Path) -> None:
    compiled = compile_file(path)
    for module, suffix in ((cassandra, "pomdp"), (pomdpx, "pomdpx")):
        if suffix == "pomdpx" and not compiled.discount < 1:
            continue
        out = tmp_path / f"m.{suffix}"
        module.write(compiled, out)
        again, found = read_quietly(module.read, out)
        assert found == []
        assert again.states == compiled.states and again.observations == compiled.observations
        assert again.allclose(compiled) and "folded_into_observations" not in again.metadata
