"""SARSOP .policy XML: fixtures in SARSOP's layout, round trips, MOMDP layout, located errors."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from compiler.errors import ModelFileError
from compiler.ir.examples import tiger
from compiler.ir.model import Model
from compiler.ir.space import FactoredSpace, Variable
from solver.policy.alpha import AlphaVectorPolicy
from solver.policy.momdp import MomdpLayout
from solver.policy.sarsop_xml import one_step_value, read_policy, write_policy

DATA = Path(__file__).resolve().parents[2] / "data" / "policies"


def valve2() -> Model:
    """formats.md's valve2: observed power (declared first), hidden valve, 3 actions."""
    states = FactoredSpace(
        [Variable("power", ("off", "on"), observed=True), Variable("valve", ("ok", "leaking"))]
    )
    actions = FactoredSpace.flat(["inspect", "repair", "toggle"], "action")
    observations = FactoredSpace.flat(["dry", "wet"], "observation")
    identity = np.eye(4)
    return Model(
        states,
        actions,
        observations,
        [identity, identity, identity[[2, 3, 0, 1]]],
        [np.full((4, 2), 0.5)] * 3,
        np.array([[-1, -5, 0], [-11, -15, -10], [-1, -5, 0], [-11, -15, -10]], dtype=float),
        b0=[0.0, 0.0, 0.8, 0.2],
        discount=0.95,
        name="valve2",
    )


def test_reads_the_sarsop_layout_fixture():
    policy = read_policy(DATA / "valve.policy")
    assert policy.vectors.tolist() == [[-34.2607, -50.0691], [-37.3018, -37.3018]]
    assert policy.actions.tolist() == [1, 2]
    assert policy.info["numObsValue"] == 1 and policy.info["vectorLength"] == 2


def test_reads_sparse_vectors():
    policy = read_policy(DATA / "sparse.policy")
    assert policy.vectors.tolist() == [[1.5, 0.0, -2.0], [0.0, 0.0, 0.0]]


finite = st.floats(allow_nan=False, allow_infinity=False, width=64)


@settings(max_examples=50, deadline=None)
@given(
    arrays(np.float64, st.tuples(st.integers(1, 6), st.integers(1, 5)), elements=finite),
    st.data(),
)
def test_written_then_read_gives_the_same_vectors(tmp_path_factory, vectors, data):
    actions = data.draw(
        arrays(np.int64, vectors.shape[0], elements=st.integers(0, 7)), label="actions"
    )
    path = tmp_path_factory.mktemp("xml") / "p.policy"
    write_policy(AlphaVectorPolicy(vectors, actions), path)
    back = read_policy(path)
    assert np.array_equal(back.vectors, vectors)  # bit for bit, -0.0 included
    assert np.array_equal(np.signbit(back.vectors), np.signbit(vectors))
    assert back.actions.tolist() == actions.tolist()


def test_written_file_is_what_sarsop_reads(tmp_path):
    path = tmp_path / "tiger.policy"
    policy = AlphaVectorPolicy(np.array([[19.3711, 19.3711], [28.4025, -81.5975]]), [0, 2])
    write_policy(policy, path, tiger())
    text = path.read_bytes()
    assert text.startswith(b'<?xml version="1.0" encoding="ISO-8859-1"?>\n')
    lines = text.decode().splitlines()
    assert lines[1] == '<Policy version="0.1" type="value" model="tiger">'
    assert lines[2] == '<AlphaVector vectorLength="2" numObsValue="1" numVectors="2">'
    # dense vectors, every number followed by a space (SARSOP misreads the last one otherwise)
    assert lines[3] == '<Vector action="0" obsValue="0">19.3711 19.3711 </Vector>'
    assert all(
        re.fullmatch(r'<Vector action="\d+" obsValue="0">(\S+ )+</Vector>', v) for v in lines[3:5]
    )
    assert "SparseVector" not in text.decode()


def test_refuses_non_finite_vectors(tmp_path):
    with pytest.raises(ValueError, match="infinite or NaN"):
        write_policy(AlphaVectorPolicy(np.array([[np.inf, 0.0]]), [0]), tmp_path / "x.policy")
    assert not (tmp_path / "x.policy").exists()


def test_momdp_layout_maps_observed_and_hidden_parts():
    layout = MomdpLayout.of(valve2())
    # flat order: off|ok off|leaking on|ok on|leaking (last variable fastest)
    assert layout.x.tolist() == [0, 0, 1, 1] and layout.y.tolist() == [0, 1, 0, 1]
    model = valve2()
    policy = read_policy(DATA / "valve2_momdp.policy", model)
    floor = -15 / (1 - 0.95)
    assert policy.vectors.tolist() == [
        [-20.5, -31.25, floor, floor],
        [floor, floor, -21.5, -32.25],
        [floor, floor, -26.0, -26.0],
    ]
    assert policy.actions.tolist() == [1, 2, 0]
    on_ok = np.array([0.0, 0.0, 1.0, 0.0])
    assert policy.action(on_ok) == 2 and policy.value(on_ok) == -21.5
    # b0 lies on power=on: SARSOP's value and the flat value agree; one backup at b0
    # (a valid lower bound too) may only improve on them
    flat_value = max(0.8 * -21.5 + 0.2 * -32.25, -26.0)
    assert policy.info["momdp_value"] == pytest.approx(flat_value)
    assert policy.lower == pytest.approx(
        max(flat_value, one_step_value(model, policy.vectors, model.b0))
    )
    assert policy.lower >= flat_value


def test_momdp_value_of_a_spread_initial_belief_is_kept_apart():
    model = valve2()
    model.b0 = np.array([0.5, 0.0, 0.25, 0.25])
    policy = read_policy(DATA / "valve2_momdp.policy", model)
    expected = 0.5 * -20.5 + max(0.25 * -21.5 + 0.25 * -32.25, 0.5 * -26.0)
    assert policy.info["momdp_value"] == pytest.approx(expected)
    assert policy.lower < expected  # the flat model does not see the power before acting


def test_momdp_write_then_read_keeps_values_on_each_observed_value(tmp_path):
    model = valve2()
    rng = np.random.default_rng(4)
    flat = AlphaVectorPolicy(rng.uniform(-30, 0, size=(5, 4)), rng.integers(0, 3, size=5))
    path = tmp_path / "valve2.policy"
    write_policy(flat, path, model)
    assert '<AlphaVector vectorLength="2" numObsValue="2" numVectors="10">' in path.read_text()
    back = read_policy(path, model)
    for x_states in ([0, 1], [2, 3]):
        for weights in rng.dirichlet(np.ones(2), size=20):
            belief = np.zeros(4)
            belief[x_states] = weights
            assert back.value(belief) == pytest.approx(flat.value(belief), abs=1e-12)
            assert back.action(belief) == flat.action(belief)
    write_policy(flat, tmp_path / "flat.policy", model, layout="flat")
    assert np.array_equal(read_policy(tmp_path / "flat.policy", model).vectors, flat.vectors)


def test_momdp_file_needs_the_model():
    with pytest.raises(ModelFileError, match="MOMDP layout") as info:
        read_policy(DATA / "valve2_momdp.policy")
    assert "pass the model" in str(info.value)


def _policy_text(body: str, header: str = 'vectorLength="2" numObsValue="1" numVectors="1"') -> str:
    return (
        '<?xml version="1.0" encoding="ISO-8859-1"?>\n<Policy version="0.1" type="value">\n'
        f"<AlphaVector {header}>\n{body}\n</AlphaVector>\n</Policy>\n"
    )


BAD_POLICIES = [
    ("not xml at all", "x.policy:1:1: error: not an XML file"),
    (
        _policy_text('<Vector action="0" obsValue="0">1 2 </Vectr>'),
        "x.policy:4:",
    ),
    (
        "<?xml version='1.0'?>\n<Model/>",
        "x.policy:2:1: error: expected <Policy> here, found <Model>",
    ),
    (
        _policy_text('<Vector action="0" obsValue="0">1 2 3 </Vector>'),
        "x.policy:4:1: error: <Vector> has 3 numbers but vectorLength is 2",
    ),
    (
        _policy_text('<Vector action="0" obsValue="0">1 two </Vector>'),
        "x.policy:4:1: error: not a number in a vector",
    ),
    (
        _policy_text('<Vector action="-1" obsValue="0">1 2 </Vector>'),
        "error: <Vector> action=-1 is negative",
    ),
    (
        _policy_text('<Vector action="0" obsValue="3">1 2 </Vector>'),
        "x.policy:4:1: error: obsValue=3 is out of range (numObsValue is 1)",
    ),
    (
        _policy_text(
            '<Vector action="0" obsValue="0">1 2 </Vector>',
            'vectorLength="2" numObsValue="1" numVectors="4"',
        ),
        "x.policy: error: numVectors says 4 but the file holds 1 vectors",
    ),
    (
        _policy_text(
            '<Vector action="0" obsValue="0">1 2 </Vector>', 'numObsValue="1" numVectors="1"'
        ),
        "x.policy:3:1: error: <AlphaVector> has no 'vectorLength' attribute",
    ),
    (
        _policy_text('<Vector action="0" obsValue="0">nan 2 </Vector>'),
        "x.policy:4:1: error: a vector holds an infinite or NaN entry",
    ),
]


@pytest.mark.parametrize(("text", "message"), BAD_POLICIES)
def test_bad_files_are_located_errors(tmp_path, monkeypatch, text, message):
    monkeypatch.chdir(tmp_path)
    Path("x.policy").write_text(text)
    with pytest.raises(ModelFileError) as info:
        read_policy("x.policy")
    assert message in str(info.value)


def test_actions_and_sizes_are_checked_against_the_model(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    Path("x.policy").write_text(_policy_text('<Vector action="3" obsValue="0">1 2 </Vector>'))
    with pytest.raises(ModelFileError, match=r"x.policy:4:1: error: action=3 is out of range"):
        read_policy("x.policy", tiger())
    Path("y.policy").write_text(
        _policy_text(
            '<Vector action="0" obsValue="0">1 2 3 </Vector>',
            'vectorLength="3" numObsValue="1" numVectors="1"',
        )
    )
    with pytest.raises(ModelFileError, match="another model"):
        read_policy("y.policy", tiger())


def test_sets_the_lower_bound_from_the_model():
    policy = read_policy(DATA / "valve.policy", tiger())
    assert policy.lower == pytest.approx(max(-42.1649, -37.3018))


def test_pomdp_py_reads_what_we_write(tmp_path):
    conversion = pytest.importorskip(
        "pomdp_py.utils.interfaces.conversion", reason="pomdp-py is not installed (optional)"
    )
    path = tmp_path / "tiger.policy"
    policy = AlphaVectorPolicy(np.array([[19.3711, 19.3711], [28.4025, -81.5975]]), [0, 2])
    write_policy(policy, path, tiger())
    names = ["listen", "open-left", "open-right"]
    theirs = conversion.AlphaVectorPolicy.construct(path, ["left", "right"], names)
    assert [(list(v), a) for v, a in theirs.alphas] == [
        (row.tolist(), names[a]) for row, a in zip(policy.vectors, policy.actions, strict=True)
    ]


def test_one_step_value_is_one_exact_backup():
    from solver.exact import exact_value_iteration

    model = tiger()
    two, three = (exact_value_iteration(model, horizon=h) for h in (2, 3))
    for belief in np.random.default_rng(0).dirichlet([1.0, 1.0], size=10):
        assert one_step_value(model, two.vectors, belief) == pytest.approx(three.value(belief))
