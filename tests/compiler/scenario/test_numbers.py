"""Every number a scenario gives follows one rule, at its own token (issue 11, class 3).

Valid numbers keep working however YAML spells them; a number written as text, NaN, infinite
or out of range is a located error naming the accepted range.
"""

import numpy as np
import pytest

from compiler.errors import ScenarioError
from compiler.pipeline import compile_text

HEAD = """\
name: n
discount: 0.95
variables: {level: ["1", "2"]}
actions: [go]
"""


def test_numbers_spelt_any_valid_way_compile():
    model = compile_text(
        HEAD
        + """\
ops:
  - function: set
    table: T
    params: {values: [[1, 0], [0.5, 0]]}
  - function: add
    table: R
    params: {value: 1e-3}
  - function: set
    table: T
    rows: "2"
    params:
      effect: {level: "2"}
      value: 5e-1
  - function: set
    table: O
    params: {values: [[1, 0], [0, 1]]}
rewards:
  - {value: -1}
"""
    )
    assert np.isclose(model.R[0, 0], -0.999)
    assert model.T[0].toarray().tolist() == [[1.0, 0.0], [0.5, 0.5]]


@pytest.mark.parametrize(
    ("ops", "location", "message"),
    [
        ('{function: set, table: O, params: {value: "0.5"}}', "6:47", "drop the quotes"),
        ("{function: set, table: O, params: {values: [[.nan, 1], [0, 1]]}}", "6:50", "is NaN"),
        ("{function: add, table: R, params: {value: .inf}}", "6:47", "is infinite"),
        ("{function: set, table: T, params: {values: [[1.5, 0], [0, 1]]}}", "6:50", r"\[0, 1\]"),
        (
            "{function: effect, table: T, params: {effect: {level: '2'}, probability: 2}}",
            "6:78",
            r"probability' must lie in \[0, 1\], not 2",
        ),
    ],
)
def test_bad_numbers_are_reported_at_their_token(ops, location, message):
    with pytest.raises(ScenarioError, match=f"s.yaml:{location}: error: .*{message}"):
        compile_text(HEAD + "ops:\n  - " + ops + "\n", "s.yaml")
