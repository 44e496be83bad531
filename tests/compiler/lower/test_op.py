"""The one check of an op (compiler.lower.op.check_op): what it refuses and where it says."""

import numpy as np
import pytest

from compiler.ir.space import FactoredSpace, Variable
from compiler.lower.functions import FUNCTIONS
from compiler.lower.op import SIGNATURES, Op, OpError, check_op

STATES = FactoredSpace([Variable("nav", ("R1", "R2")), Variable("battery", ("low", "mid", "full"))])
SEEN = FactoredSpace([Variable("light", ("on", "off"))])


def test_every_function_has_a_signature_and_every_signature_a_function():
    assert list(FUNCTIONS) == list(SIGNATURES)
    assert all(FUNCTIONS[name].signature is SIGNATURES[name] for name in FUNCTIONS)


@pytest.mark.parametrize(
    ("op", "message", "path", "at_key"),
    [
        (Op("sett", "T"), "unknown function 'sett'", ("function",), False),
        (Op("set", "Q"), "unknown table 'Q'", ("table",), False),
        (Op("frame", "O"), "'frame' cannot edit table O", ("table",), False),
        (Op("add", "R", cols="R1|low"), "'cols' must be '*'", ("cols",), False),
        (Op("set", "T", params=[1]), "params must be a mapping", ("params",), False),
        (
            Op("set", "T", params={"valeu": 1}),
            "unknown parameter 'valeu'",
            ("params", "valeu"),
            True,
        ),
        (
            Op("set", "T", params={"values": [[0.5, float("inf")]]}),
            "params.values[0][1] is infinite",
            ("params", "values", 0, 1),
            False,
        ),
        (
            Op("set", "T", params={"values": np.array([[0.5, np.nan]])}),
            "params.values[0][1] is NaN",
            ("params", "values", 0, 1),
            False,
        ),
        (
            Op("set", "O", params={"effect": {}, "value": 1}),
            "applies to T only",
            ("params", "effect"),
            True,
        ),
        (
            Op("frame", "T", params={"effect": {"battry": "low"}}),
            "unknown variable 'battry' in params.effect",
            ("params", "effect", "battry"),
            True,
        ),
        (
            Op("frame", "T", params={"effect": {"battery": "lo"}}),
            "unknown value 'lo' for variable 'battery' in params.effect",
            ("params", "effect", "battery"),
            False,
        ),
        (
            Op("frame", "T", params={"effect": {"battery": {"shift": 0.5}}}),
            "shift must be an integer",
            ("params", "effect", "battery", "shift"),
            False,
        ),
        (
            Op("effect", "O", params={"effect": {"nav": "R1"}, "probability": 0.5}),
            "unknown variable 'nav' in params.effect",  # an O effect names observations
            ("params", "effect", "nav"),
            True,
        ),
    ],
)
def test_check_op_names_the_mistake_and_where_it_is(op, message, path, at_key):
    with pytest.raises(OpError) as info:
        check_op(op, STATES, SEEN)
    assert message in info.value.message
    assert (info.value.path, info.value.at_key) == (path, at_key)


def test_only_typed_ops_must_write_probabilities():
    weights = Op("set", "T", rows="R1|low", cols="R2|low", params={"value": 3.0})
    check_op(weights, STATES, SEEN)  # a later normalize may turn weights into probabilities
    with pytest.raises(OpError, match=r"probability 'value' must lie in \[0, 1\], not 3.0"):
        check_op(weights, STATES, SEEN, typed=True)
    check_op(Op("add", "R", params={"value": 3.0}), STATES, SEEN, typed=True)
