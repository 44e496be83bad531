"""A ``.policy`` file fits the model file it was written for: flat for ``.pomdp`` (and ``.yaml``,
``.npz``), MOMDP for a POMDPX with fully observed variables; ``--policy-layout`` overrides;
pomdp_py reads our flat policy for delivery.pomdp."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from compiler import compile_file, load_model, save_model
from compiler.cli import main
from compiler.ir.examples import tiger
from compiler.ir.model import Model
from compiler.ir.space import FactoredSpace, Variable
from solver.policy.files import load_policy, save_policy
from solver.policy.momdp import policy_layout
from solver.solve import solve

DELIVERY = Path(__file__).resolve().parents[3] / "scenarios" / "delivery.yaml"
#: delivery: 48 states = place 4 x door 2 x battery 3 (observed) x parcel 2
FLAT = ('vectorLength="48"', 'numObsValue="1"')
MOMDP = ('vectorLength="16"', 'numObsValue="3"')


@pytest.fixture(scope="module")
def delivery(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """delivery.yaml and its .pomdp, .pomdpx and .npz exports, as ``pomdpc compile`` writes them."""
    folder = tmp_path_factory.mktemp("delivery")
    model = compile_file(DELIVERY)
    files = {"yaml": DELIVERY}
    for suffix in ("pomdp", "pomdpx", "npz"):
        files[suffix] = folder / f"delivery.{suffix}"
        save_model(model, files[suffix])
    return files


def header(path: Path) -> tuple[str, str]:
    """``vectorLength`` and ``numObsValue`` of a .policy file."""
    text = path.read_text(encoding="ISO-8859-1")
    found = re.search(r'(vectorLength="\d+") (numObsValue="\d+")', text)
    assert found is not None, text[:300]
    return found.group(1), found.group(2)


def observed_door() -> Model:
    states = FactoredSpace([Variable("door", ("open", "shut"), observed=True)])
    seen = FactoredSpace.flat(["open", "shut"], "seen")
    actions = FactoredSpace.flat(["go"], "action")
    return Model(states, actions, seen, [np.eye(2)], [np.eye(2)], np.zeros((2, 1)), [1, 0], 0.9)


@pytest.mark.parametrize(
    ("model_file", "expected"),
    [
        ("m.pomdp", "flat"),
        ("m.POMDP", "flat"),
        ("m.pomdpx", "momdp"),
        ("m.yaml", "flat"),
        ("m.npz", "flat"),
    ],
)
def test_the_layout_follows_the_model_file(model_file: str, expected: str) -> None:
    assert policy_layout(observed_door(), model_file) == expected
    assert policy_layout(tiger(), model_file) == "flat"  # nothing observed: always flat


def test_without_a_file_the_format_the_model_was_read_from_decides() -> None:
    model = observed_door()
    assert policy_layout(model) == "momdp"  # built in memory: as pomdpsol writes it
    model.metadata["format"] = "pomdp"
    assert policy_layout(model) == "flat"
    model.metadata["format"] = "pomdpx"
    assert policy_layout(model) == "momdp"


@pytest.mark.parametrize(
    ("suffix", "option", "expected"),
    [
        ("pomdp", None, FLAT),
        ("pomdpx", None, MOMDP),
        ("yaml", None, FLAT),
        ("npz", None, FLAT),
        ("pomdpx", "flat", FLAT),
        ("pomdp", "momdp", MOMDP),
        ("pomdpx", "auto", MOMDP),
    ],
)
def test_solve_writes_the_layout_the_model_file_needs(
    delivery: dict[str, Path], tmp_path: Path, suffix: str, option: str | None, expected: tuple
) -> None:
    out = tmp_path / "delivery.policy"
    argv = ["solve", str(delivery[suffix]), "--timeout", "0.5", "--quiet", "-o", str(out)]
    if option is not None:
        argv += ["--policy-layout", option]
    assert main(argv) == 0
    assert header(out) == expected
    # the reader takes both layouts, with the model read from any of the files
    model = compile_file(DELIVERY)
    policy = load_policy(out, model)
    assert policy.vectors.shape[1] == model.num_states


@pytest.mark.parametrize("split", [False, True])
def test_both_layouts_read_back_to_the_same_values_where_the_battery_is_known(
    delivery: dict[str, Path], tmp_path: Path, split: bool
) -> None:
    model = compile_file(DELIVERY)
    # delivery is small, so the search keeps flat vectors unless asked to split them per
    # battery level (solver.bounds.momdp_alpha_set.MOMDP_FROM_STATES)
    policy = solve(model, "sarsop", timeout=1.0, seed=0, momdp=split or None)
    assert (policy.layout is not None) is split
    for layout in ("flat", "momdp"):
        save_policy(policy, tmp_path / f"{layout}.policy", model, layout=layout)
    flat = load_policy(tmp_path / "flat.policy", model)
    momdp = load_policy(tmp_path / "momdp.policy", model)
    # a split policy's flat file holds its vectors over all states, the floor
    # min R / (1 - discount) on the other battery levels
    floor = float(model.R.min()) / (1.0 - model.discount)
    assert np.array_equal(flat.vectors, policy.flat_vectors(floor))
    battery = model.states.decode(np.arange(model.num_states))[:, model.states.position("battery")]
    rng = np.random.default_rng(3)
    for value in range(3):
        for weights in rng.dirichlet(np.ones(16), size=10):
            belief = np.zeros(model.num_states)
            belief[battery == value] = weights
            assert momdp.value(belief) == pytest.approx(flat.value(belief), abs=1e-9)


def test_pomdp_py_reads_our_flat_policy_for_delivery_pomdp(
    delivery: dict[str, Path], tmp_path: Path
) -> None:
    conversion = pytest.importorskip(
        "pomdp_py.utils.interfaces.conversion", reason="pomdp_py is not installed"
    )
    out = tmp_path / "delivery.policy"
    argv = ["solve", str(delivery["pomdp"]), "--timeout", "1", "--quiet", "-o", str(out)]
    assert main(argv) == 0
    model = load_model(delivery["pomdp"])
    states, actions = list(range(model.num_states)), list(range(model.num_actions))
    theirs = conversion.AlphaVectorPolicy.construct(str(out), states, actions)
    ours = load_policy(out, model)
    rng = np.random.default_rng(0)
    for belief in [model.b0, *rng.dirichlet(np.ones(model.num_states), size=5)]:
        as_dict = {s: float(belief[s]) for s in states}
        assert theirs.value(as_dict) == pytest.approx(ours.value(belief), abs=1e-9)
