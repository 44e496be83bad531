"""Policy files by extension: .npz loads back bit-identically, .policy via SARSOP XML."""

from __future__ import annotations

import numpy as np
import pytest

from compiler.errors import ModelFileError
from compiler.ir.examples import tiger
from solver.policy.alpha import AlphaVectorPolicy, BoundsHistory
from solver.policy.files import load_policy, save_policy


def _policy() -> AlphaVectorPolicy:
    history = BoundsHistory()
    history.record(0.1, -20.0, 60.0)
    history.record(0.5, 19.0, 19.5)
    vectors = np.array([[19.37110000000001, 19.3711], [28.4025, -81.5975], [-0.0, 1e-300]])
    return AlphaVectorPolicy(
        vectors,
        [0, 2, 1],
        lower=19.0,
        upper=19.5,
        history=history,
        method="sarsop",
        info={"iterations": 3},
    )


@pytest.mark.parametrize("name", ["p.npz", "P.NPZ", "p.policy"])
def test_round_trip_by_extension(tmp_path, name):
    policy = _policy()
    save_policy(policy, tmp_path / name, tiger())
    back = load_policy(tmp_path / name, tiger())
    assert back.vectors.tobytes() == policy.vectors.tobytes()
    assert back.actions.tolist() == policy.actions.tolist()


def test_npz_keeps_bounds_history_and_method(tmp_path):
    save_policy(_policy(), tmp_path / "p.npz")
    back = load_policy(tmp_path / "p.npz")
    assert (back.lower, back.upper, back.method, back.info) == (
        19.0,
        19.5,
        "sarsop",
        {"iterations": 3},
    )
    assert back.history.as_array().tolist() == _policy().history.as_array().tolist()


def test_unknown_extension_is_a_clear_error(tmp_path):
    with pytest.raises(ModelFileError, match=r"cannot tell the policy format of 'p.polcy'") as info:
        save_policy(_policy(), tmp_path / "p.polcy")
    assert "did you mean '.policy'?" in str(info.value)
    with pytest.raises(ModelFileError, match="use a .npz"):
        load_policy(tmp_path / "policy")


def test_missing_file_and_wrong_model(tmp_path):
    with pytest.raises(ModelFileError, match="no such file"):
        load_policy(tmp_path / "absent.npz")
    save_policy(AlphaVectorPolicy(np.zeros((1, 3)), [0]), tmp_path / "three.npz")
    with pytest.raises(ModelFileError, match="3 entries but the model has 2 states"):
        load_policy(tmp_path / "three.npz", tiger())
    save_policy(AlphaVectorPolicy(np.zeros((1, 2)), [5]), tmp_path / "act.npz")
    with pytest.raises(ModelFileError, match="uses action 5 but the model has 3 actions"):
        load_policy(tmp_path / "act.npz", tiger())
