"""A rule-based scenario without an Idle block compiles with a located warning (seed 002 IV.A)."""

import warnings

import pytest

from compiler.errors import PomdpcWarning
from compiler.pipeline import compile_text

HEADER = """name: w
discount: 0.9
variables:
  navigation: [LabRegC, Kitchen]
  dialog: [NoDialog, Greeted]
  activity: [Absent, Facing]
rules:
"""


def test_rules_without_an_idle_block_warn_at_the_first_rule():
    with pytest.warns(PomdpcWarning, match="no rule makes an idle action") as caught:
        compile_text(HEADER + "  - [Introduction0, LabRegC]\n  - [Localisation0]\n")
    (warning,) = [w.message for w in caught if isinstance(w.message, PomdpcWarning)]
    assert str(warning.location) == "<string>:8:5"
    assert warning.hint == "add the rule [Idle0]"


@pytest.mark.parametrize(
    "text",
    [
        HEADER + "  - [Idle0]\n  - [Introduction0, LabRegC]\n  - [Localisation0]\n",
        "name: n\ndiscount: 0.9\nvariables: {v: [a]}\nactions: [go]\n"
        "ops: [{function: set, table: O, params: {value: 1}}]\n",
    ],
    ids=["with-idle", "no-rules"],
)
def test_an_idle_block_or_no_rules_compile_silently(text):
    with warnings.catch_warnings():
        warnings.simplefilter("error", PomdpcWarning)
        compile_text(text)
