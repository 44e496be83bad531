"""``specifications:``: LTL texts kept unparsed, with the place each starts, into the model."""

from __future__ import annotations

import pytest

from compiler.errors import PomdpcError
from compiler.ir.model import Model
from compiler.pipeline import compile_text
from tests.conftest import PROJECT

TIGER = (PROJECT / "scenarios" / "tiger.yaml").read_text(encoding="utf-8")


def _scenario(specifications: str) -> str:
    return TIGER + "specifications:\n" + specifications


def test_texts_and_places_reach_the_model_and_its_npz(tmp_path) -> None:
    text = _scenario('  reach: "F tiger_left"\n  plain: G F tiger_right\n')
    model = compile_text(text, "tiger.yaml")
    line = TIGER.count("\n") + 2  # the line after 'specifications:'
    assert model.metadata["specifications"] == {
        "reach": {"text": "F tiger_left", "file": "tiger.yaml", "line": line, "column": 11},
        "plain": {"text": "G F tiger_right", "file": "tiger.yaml", "line": line + 1, "column": 10},
    }
    model.save(tmp_path / "tiger.npz")
    assert (
        Model.load(tmp_path / "tiger.npz").metadata["specifications"]
        == (model.metadata["specifications"])
    )


def test_a_scenario_without_specifications_keeps_none() -> None:
    assert "specifications" not in compile_text(TIGER, "tiger.yaml").metadata


@pytest.mark.parametrize(
    ("entry", "message"),
    [
        ("  reach: [F, tiger_left]\n", "specification 'reach' must be an LTL formula as text"),
        ('  reach: ""\n', "specification 'reach' is empty"),
        ("  reach: 3\n", "specification 'reach' must be an LTL formula as text"),
    ],
)
def test_what_is_not_a_formula_text_is_a_located_error(entry: str, message: str) -> None:
    with pytest.raises(PomdpcError) as caught:
        compile_text(_scenario(entry), "tiger.yaml")
    line = TIGER.count("\n") + 2
    assert caught.value.format().startswith(f"tiger.yaml:{line}:10: error: {message}")


def test_specifications_must_be_a_mapping() -> None:
    with pytest.raises(PomdpcError, match="specifications must be a mapping"):
        compile_text(TIGER + 'specifications: "F tiger_left"\n', "tiger.yaml")
