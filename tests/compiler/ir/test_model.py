import numpy as np
import pytest
import scipy.sparse as sp

from compiler.ir.model import Model, expected_reward
from compiler.ir.space import FactoredSpace, Variable


def valve(**overrides):
    states = FactoredSpace(
        [Variable("power", ("off", "on"), observed=True), Variable("valve", ("ok", "leaking"))]
    )
    actions = FactoredSpace.flat(["wait", "repair"], "action")
    observations = FactoredSpace.flat(["dry", "wet"], "observation")
    T = [np.kron(np.eye(2), [[0.9, 0.1], [0.0, 1.0]]), np.kron(np.eye(2), [[1, 0], [1, 0]])]
    O = [np.tile([[0.8, 0.2], [0.3, 0.7]], (2, 1))] * 2
    R = np.array([[0, -5], [-10, -5], [0, -5], [-10, -5]], dtype=float)
    args = dict(
        states=states,
        actions=actions,
        observations=observations,
        T=T,
        O=O,
        R=R,
        b0=np.array([0.0, 0.0, 0.8, 0.2]),
        discount=0.95,
        name="valve2",
        labels={"leaking": states.mask({"valve": "leaking"})},
        provenance=[{"op": "set", "line": 3}],
        metadata={"source": "test"},
    )
    args.update(overrides)
    return Model(**args)


def test_model_is_sparse_and_sized():
    m = valve()
    assert all(sp.isspmatrix_csr(t) for t in m.T + m.O)
    assert m.summary()["states"] == 4
    assert m.observed_variables == ["power"]
    assert m.nnz_T == 6 + 4


def test_npz_round_trip_is_lossless(tmp_path):
    m = valve()
    m.save(tmp_path / "valve.npz")
    back = Model.load(tmp_path / "valve.npz")
    assert back.allclose(m, rtol=0, atol=0)
    assert back.states == m.states and back.states.variables[0].observed
    assert back.labels["leaking"].tolist() == m.labels["leaking"].tolist()
    assert back.provenance == m.provenance and back.metadata == m.metadata
    for a in range(2):
        assert np.array_equal(back.T[a].indptr, m.T[a].indptr)


def test_shape_errors():
    with pytest.raises(ValueError, match="expected 2 transition"):
        valve(T=[np.eye(4)])


def test_expected_reward_folds_end_state_and_observation():
    T = [sp.csr_matrix([[0.5, 0.5], [0.0, 1.0]])]
    O = [sp.csr_matrix([[1.0, 0.0], [0.25, 0.75]])]
    r_saso = [[np.array([[0, 0], [0, 4.0]]), np.array([[0, 8.0], [0, 0]])]]
    got = expected_reward(T, O, R_saso=r_saso)
    # s=0: 0.5*(1.0*0) + 0.5*(0.25*0 + 0.75*8) = 3 ; s=1: 1.0*(0.25*4 + 0.75*0) = 1
    assert got.ravel().tolist() == [3.0, 1.0]


def test_atomic_outputs_get_ordinary_permissions(tmp_path):
    import os
    import stat

    valve().save(tmp_path / "m.npz")
    mode = stat.S_IMODE(os.stat(tmp_path / "m.npz").st_mode)
    mask = os.umask(0)
    os.umask(mask)
    assert mode == 0o666 & ~mask
    assert not [p for p in tmp_path.iterdir() if p.name.endswith(".tmp")]
