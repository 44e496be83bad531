"""A model's specifications parsed where they are used: formulas, or errors at the YAML place."""

from __future__ import annotations

import pytest

from compiler.pipeline import compile_text
from solver.ltl.parser import LtlError
from solver.ltl.specifications import model_specifications
from solver.ltl.syntax import to_text
from tests.conftest import PROJECT

TIGER = (PROJECT / "scenarios" / "tiger.yaml").read_text(encoding="utf-8")
LINE = TIGER.count("\n") + 2  # the first line under 'specifications:'


def _model(*entries: str):
    text = TIGER + "specifications:\n" + "".join(f"  {e}\n" for e in entries)
    return compile_text(text, "tiger.yaml")


def test_formulas_in_the_scenarios_order() -> None:
    model = _model('safe: "G !tiger_left"', "live: G F tiger_right")
    formulas = model_specifications(model)
    assert list(formulas) == ["safe", "live"]
    assert to_text(formulas["live"]) == "(G (F tiger_right))"


def test_a_syntax_error_points_at_its_column_in_the_yaml() -> None:
    model = _model('broken: "G (tiger_left U tiger_right"')
    with pytest.raises(LtlError) as caught:
        model_specifications(model)
    # '  broken: "' puts the text at column 12; its 27 characters end before column 39
    assert caught.value.format() == f'tiger.yaml:{LINE}:39: error: expected ")"'


def test_an_unknown_proposition_points_at_its_first_use_with_the_nearest_label() -> None:
    model = _model('ok: "F tiger_left"', 'reach: "F tiger_left & G !tigr_right"')
    with pytest.raises(LtlError) as caught:
        model_specifications(model)
    message = caught.value.format()
    # the text starts at column 11; 'tigr_right' is its 19th character
    assert message.startswith(f"tiger.yaml:{LINE + 1}:29: error: unknown proposition 'tigr_right'")
    assert "did you mean 'tiger_right'" in message


def test_a_model_without_specifications_has_no_formulas() -> None:
    assert model_specifications(compile_text(TIGER, "tiger.yaml")) == {}
