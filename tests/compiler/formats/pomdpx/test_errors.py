"""Malformed POMDPX files are refused at the element's line; the writer refuses discount 1."""

import subprocess
import sys

import numpy as np
import pytest

from compiler.errors import ModelFileError, ValidationError
from compiler.formats.pomdpx.file import read, write
from compiler.ir.model import Model
from compiler.ir.space import FactoredSpace
from tests.compiler.formats.cassandra.test_errors import position
from tests.compiler.formats.pomdpx.test_grammar import (
    B0,
    O_HALF,
    T_IDENTITY,
    VALVE2,
    flat_file,
    reward,
)

GOOD = flat_file(B0 + T_IDENTITY + O_HALF + reward("act", ("*", 1)))

# (id, text, text at the reported element (first occurrence), message fragment)
CASES = [
    ("xml-syntax", GOOD.replace("</Discount>", "</Discunt>"), "</Discunt>", "malformed XML"),
    ("root", GOOD.replace("pomdpx", "pomdp"), "<pomdp ", "not <pomdpx>"),
    (
        "unknown-parent",
        GOOD.replace("<Parent>act x_0", "<Parent>act x_O"),
        "<Parent>act x_O",
        "unknown variable 'x_O' (did you mean",
    ),
    (
        "unknown-value",
        GOOD.replace("<Instance>* *</Instance>", "<Instance>* c</Instance>"),
        "<Instance>* c",
        "unknown value 'c' of variable 'z'",
    ),
    (
        "table-length",
        GOOD.replace("<ProbTable>uniform", "<ProbTable>0.5 0.25 0.25"),
        "<ProbTable>0.5 0.25",
        "has 3 numbers, the Instance's '-' tokens need 2",
    ),
    (
        "token-count",
        GOOD.replace("<Instance>* - -</Instance>", "<Instance>* -</Instance>"),
        "<Instance>* -<",
        "has 2 tokens, expected 3 (act x_0 x_1)",
    ),
    (
        "not-a-number",
        GOOD.replace("<ProbTable>0.5</ProbTable>", "<ProbTable>half</ProbTable>"),
        "<ProbTable>half",
        "'half' in <ProbTable> is not a number",
    ),
    (
        "negative",
        GOOD.replace("<ProbTable>0.5</ProbTable>", "<ProbTable>-0.5</ProbTable>"),
        "<ProbTable>-0.5",
        "negative probability",
    ),
    (
        "dd-table",
        GOOD.replace(
            "<Parameter><Entry><Instance>* - -", '<Parameter type="DD"><Entry><Instance>* - -'
        ),
        '<Parameter type="DD"',
        "Parameter type 'DD' is not supported",
    ),
    (
        "identity-shape",
        GOOD.replace(
            "<Instance>* - -</Instance><ProbTable>identity",
            "<Instance>- * -</Instance><ProbTable>identity",
        ),
        "<ProbTable>identity",
        "'identity' needs '- -'",
    ),
    (
        "two-condprobs",
        GOOD.replace(
            "</CondProb></StateTransitionFunction>",
            "</CondProb><CondProb><Var>x_1</Var><Parent>x_0 act</Parent><Parameter><Entry>"
            "<Instance>- * -</Instance><ProbTable>0.5 0.5 0.5 0.5</ProbTable></Entry></Parameter>"
            "</CondProb></StateTransitionFunction>",
        ),
        "<CondProb><Var>x_1</Var><Parent>x_0 act",
        "'x_1' has two <CondProb>",
    ),
    (
        "no-action",
        GOOD.replace('<ActionVar vname="act"><ValueEnum>go stay</ValueEnum></ActionVar>', ""),
        "<Variable>",
        "no <ActionVar>",
    ),
    (
        "child-section",
        GOOD.replace("<Var>z</Var>", "<Var>x_1</Var>"),
        "<Var>x_1</Var><Parent>x_1",
        "variable 'x_1' cannot appear here in <ObsFunction>",
    ),
    ("discount", GOOD.replace("<Discount>0.9", "<Discount>nine"), "<Discount>nine", "not a number"),
]


@pytest.mark.parametrize(
    ("text", "marker", "fragment"), [c[1:] for c in CASES], ids=[c[0] for c in CASES]
)
def test_malformed_file_is_located(tmp_path, text, marker, fragment):
    path = tmp_path / "bad.pomdpx"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(ModelFileError) as caught:
        read(path)
    rendered = str(caught.value)
    line, column = position(text, marker)
    if "malformed XML" in fragment:  # expat points inside the closing tag
        assert rendered.startswith(f"{path}:{line}:"), rendered
    else:
        assert rendered.startswith(f"{path}:{line}:{column}: error: "), rendered
    assert fragment in rendered


def test_cli_exits_2_without_traceback(tmp_path):
    path = tmp_path / "bad.pomdpx"
    path.write_text(CASES[2][1], encoding="utf-8")
    done = subprocess.run(
        [sys.executable, "-m", "compiler", "info", str(path)],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 2
    assert done.stderr.startswith(f"{path}:") and "unknown variable 'x_O'" in done.stderr
    assert "Traceback" not in done.stderr


def tiny(discount):
    return Model(
        FactoredSpace.flat(["a", "b"]),
        FactoredSpace.flat(["go"], "action"),
        FactoredSpace.flat(["z"], "observation"),
        [np.eye(2)],
        [np.ones((2, 1))],
        np.zeros((2, 1)),
        np.full(2, 0.5),
        discount,
    )


def test_writer_refuses_discount_one(tmp_path):
    with pytest.raises(ValidationError, match="POMDPX needs a discount below 1"):
        write(tiny(1.0), tmp_path / "m.pomdpx")
    assert not (tmp_path / "m.pomdpx").exists()


def test_written_file_begins_with_the_xml_declaration(tmp_path):
    write(tiny(0.9), tmp_path / "m.pomdpx")
    assert (tmp_path / "m.pomdpx").read_bytes().startswith(b"<?xml")


def test_valve2_example_is_read_without_warnings(tmp_path):
    path = tmp_path / "valve2.pomdpx"
    path.write_text(VALVE2)
    assert read(path).metadata["warnings"] == []
