"""``Model.reward_parts``: R per category through ``.npz``, its sum held by the checker."""

import numpy as np

from compiler.ir.check import check_model
from compiler.ir.model import Model
from compiler.ir.space import FactoredSpace

S = FactoredSpace.flat(["a", "b"])
A = FactoredSpace.flat(["go", "stay"], "action")


def test_parts_survive_npz_and_the_checker_holds_their_sum(tmp_path):
    R = np.array([[1.0, -2.0], [0.5, 3.0]])
    split = {"b": R - 1.0, "a": np.ones((2, 2))}
    model = Model(S, A, S, [np.eye(2)] * 2, [np.eye(2)] * 2, R, [1.0, 0.0], 0.9, reward_parts=split)
    model.save(tmp_path / "m.npz")
    loaded = Model.load(tmp_path / "m.npz")
    assert loaded.reward_categories == ["b", "a"]  # their order is kept
    for category, part in split.items():
        assert np.array_equal(loaded.reward_parts[category], part)
    assert loaded.summary()["reward_categories"] == ["b", "a"]
    assert not [d for d in check_model(loaded) if d.code == "reward-parts"]
    loaded.reward_parts["a"][1, 1] += 1e-6
    (error,) = [d for d in check_model(loaded) if d.code == "reward-parts"]
    assert error.severity == "error" and "state 'b' under action 'stay'" in error.message


def test_models_without_parts_are_as_before(tmp_path):
    model = Model(S, A, S, [np.eye(2)] * 2, [np.eye(2)] * 2, np.zeros((2, 2)), [1.0, 0.0], 0.9)
    model.save(tmp_path / "m.npz")
    loaded = Model.load(tmp_path / "m.npz")
    assert loaded.reward_parts is None and loaded.reward_categories == []
