"""The superimposition rule of compiler.lower.build (module docstring, docs/lower-tier.md)."""

import numpy as np
import pytest

from compiler.ir.space import FactoredSpace, Variable
from compiler.lower.build import Op, apply_ops

S = FactoredSpace([Variable("nav", ("Hall", "Kitchen")), Variable("human", ("Far", "Near"))])


def T_of(ops, actions=None):
    return apply_ops(S, ops, actions=actions).T[0].toarray()


def entry(value, function="set"):
    key = "factor" if function == "scale" else "value"
    return Op(function, "T", rows="Hall|Far", cols="Hall|Near", params={key: value})


def test_ops_apply_in_list_order_and_the_later_set_wins():
    assert T_of([entry(0.3), entry(0.6)])[0, 1] == 0.6
    assert T_of([entry(0.6), entry(0.3)])[0, 1] == 0.3


def test_set_add_and_scale_combine_with_what_is_there_in_order():
    assert T_of([entry(0.2), entry(0.1, "add")])[0, 1] == pytest.approx(0.3)
    assert T_of([entry(0.1, "add"), entry(0.2)])[0, 1] == pytest.approx(0.2)
    assert T_of([entry(0.2), entry(0.1, "add"), entry(2.0, "scale")])[0, 1] == pytest.approx(0.6)
    assert T_of([entry(0.2), entry(2.0, "scale"), entry(0.1, "add")])[0, 1] == pytest.approx(0.5)


def test_scale_never_creates_entries_but_add_does():
    assert T_of([entry(5.0, "scale")])[0, 1] == 0.0
    assert T_of([entry(0.4, "add")])[0, 1] == 0.4


def test_row_defining_functions_replace_earlier_entries_of_their_rows_only():
    ops = [Op("add", "T", params={"value": 0.5}), Op("frame", "T", rows={"human": "Far"})]
    T = T_of(ops)
    far, near = S.select({"human": "Far"}), S.select({"human": "Near"})
    np.testing.assert_array_equal(T[far], np.eye(S.size)[far])
    np.testing.assert_array_equal(T[near], np.eye(S.size)[near] + 0.5)


def _effect_matrix(p, variable, value):
    """Dense matrix of 'move p of the mass to <variable>=<value>' over destination states."""
    E = (1 - p) * np.eye(S.size)
    for s in range(S.size):
        values = S.values_of(s)
        values[variable] = value
        E[s, S.index([values[v.name] for v in S.variables])] += p
    return E


def test_redistributing_functions_compose_in_file_order():
    """effect and gaussian act on the end state: T_new = T_old @ K, so order is composition."""
    approach = Op("effect", "T", params={"effect": {"human": "Near"}, "probability": 0.7})
    wander = Op("effect", "T", params={"effect": {"nav": "Kitchen"}, "probability": 0.4})
    E1, E2 = _effect_matrix(0.7, "human", "Near"), _effect_matrix(0.4, "nav", "Kitchen")
    np.testing.assert_allclose(T_of([approach, wander]), E1 @ E2)
    np.testing.assert_allclose(T_of([wander, approach]), E2 @ E1)
    start = [Op("set", "T", rows="Hall|Far", params={"values": [0.1, 0.2, 0.3, 0.4]})]
    base = T_of(start)
    np.testing.assert_allclose(T_of(start + [approach]), base @ E1)


def test_op_on_an_action_pattern_applies_to_each_action_in_turn():
    A = FactoredSpace.flat(["a0", "a1"], "action")
    ops = [
        Op("set", "T", actions="a1", params={"values": np.full((4, 4), 0.25)}),
        Op("interpolate", "T", actions="*", params={"toward": "a1", "weight": 0.5}),
    ]
    result = apply_ops(S, ops, actions=A)
    np.testing.assert_allclose(result.T[0].toarray(), 0.5 * np.eye(4) + 0.125)
    np.testing.assert_allclose(result.T[1].toarray(), 0.25)


def test_nothing_is_normalised_implicitly():
    T = T_of([Op("set", "T", rows="Hall|Far", cols="Kitchen|Far", params={"value": 0.5})])
    assert T[0].sum() == 1.5
    T = T_of(
        [
            Op("set", "T", rows="Hall|Far", cols="Kitchen|Far", params={"value": 0.5}),
            Op("normalize", "T"),
        ]
    )
    assert T[0].tolist() == pytest.approx([2 / 3, 0, 1 / 3, 0])
