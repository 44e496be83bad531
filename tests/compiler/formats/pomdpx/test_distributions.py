"""Issue 11: POMDPX rows and beliefs that are not distributions are errors at their table, XML
that declares entities is refused at its ``<!DOCTYPE>``, and bytes that are not XML say so."""

import warnings

import numpy as np
import pytest

from compiler.errors import ModelFileError
from compiler.formats.pomdpx.file import read
from compiler.formats.pomdpx.xml_tree import parse_text
from compiler.ir.check import TOLERANCES
from tests.compiler.formats.pomdpx.test_grammar import B0, O_HALF, T_IDENTITY, flat_file, reward

R0 = reward("act", ("*", 0))


def refused(tmp_path, text: str | bytes) -> ModelFileError:
    path = tmp_path / "m.pomdpx"
    path.write_bytes(text if isinstance(text, bytes) else text.encode("utf-8"))
    with pytest.raises(ModelFileError) as caught:
        read(path)
    assert caught.value.location.file == str(path)
    return caught.value


def line_of(text: str, marker: str) -> int:
    return text[: text.index(marker)].count("\n") + 1


@pytest.mark.parametrize(
    ("body", "marker", "fragment"),
    [
        (  # the case test_grammar.py used to accept with a warning
            B0 + T_IDENTITY + O_HALF.replace("0.5", "0.6") + R0,
            "<ProbTable>0.6",
            "the distribution of 'z' given x_1=a sums to 1.2, not 1 (1 more rows too)",
        ),
        (
            B0.replace("uniform", "0.7 0.7") + T_IDENTITY + O_HALF + R0,
            "<ProbTable>0.7 0.7",
            "the distribution of 'x_0' sums to 1.4, not 1",
        ),
        (
            B0.replace("uniform", "1.5 0") + T_IDENTITY + O_HALF + R0,
            "<ProbTable>1.5 0",
            "the distribution of 'x_0' sums to 1.5, not 1",
        ),
        (
            B0
            + T_IDENTITY.replace(
                "</Parameter>",
                "<Entry><Instance>go a -</Instance><ProbTable>0.9 0.5</ProbTable></Entry>"
                "</Parameter>",
            )
            + O_HALF
            + R0,
            "<ProbTable>0.9 0.5",
            "the distribution of 'x_1' given act=go, x_0=a sums to 1.4, not 1",
        ),
        (
            B0.replace("uniform", "1.2 -0.2") + T_IDENTITY + O_HALF + R0,
            "<ProbTable>1.2 -0.2",
            "<ProbTable> holds the negative probability -0.2",
        ),
    ],
    ids=["obs-row", "belief-sum", "belief-above-one", "transition-row", "negative"],
)
def test_a_table_that_is_no_distribution_is_an_error_at_its_prob_table(
    tmp_path, body, marker, fragment
):
    text = flat_file(body)
    error = refused(tmp_path, text)
    assert fragment in error.message
    assert error.location.line == line_of(text, marker)


def test_the_error_points_at_the_entry_that_wrote_the_row_last(tmp_path):
    """An Entry that overwrites a good row with a bad one is the one blamed."""
    late = "<Entry><Instance>go b -</Instance><ProbTable>0.5 0.6</ProbTable></Entry></Parameter>"
    text = flat_file(B0 + T_IDENTITY.replace("\n</Parameter>", "\n" + late) + O_HALF + R0)
    error = refused(tmp_path, text)
    assert error.location.line == line_of(text, "<ProbTable>0.5 0.6")
    assert "given act=go, x_0=b sums to 1.1" in error.message


def test_typed_in_numbers_within_the_tolerance_are_read(tmp_path):
    off = 1.0 + TOLERANCES.typed / 2
    text = flat_file(B0.replace("uniform", f"0.5 {off - 0.5!r}") + T_IDENTITY + O_HALF + R0)
    path = tmp_path / "m.pomdpx"
    path.write_text(text)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        model = read(path)
    assert model.b0.sum() == pytest.approx(off)


def test_missing_rows_stay_a_warning(tmp_path):
    """SARSOP's 'missing transitions' (no Entry for a parent combination) loads, warned."""
    text = flat_file(B0 + T_IDENTITY.replace("* - -", "go - -") + O_HALF + R0)
    path = tmp_path / "m.pomdpx"
    path.write_text(text)
    with pytest.warns(UserWarning, match="no distribution of 'x_1'"):
        model = read(path)
    assert np.asarray(model.T[1].sum(axis=1)).ravel().tolist() == [0.0, 0.0]


@pytest.mark.parametrize(
    ("doctype", "fragment"),
    [
        (
            '<!DOCTYPE pomdpx [<!ENTITY x SYSTEM "file:///etc/passwd">]>',
            "declares the external entity 'x' (SYSTEM 'file:///etc/passwd')",
        ),
        ('<!DOCTYPE pomdpx [<!ENTITY a "aaaa"><!ENTITY b "&a;&a;&a;">]>', "the entity 'a'"),
        ('<!DOCTYPE pomdpx [<!ENTITY % p SYSTEM "http://x/y.dtd"> %p;]>', "parameter entity 'p'"),
    ],
    ids=["external", "bomb", "parameter"],
)
def test_entity_declarations_are_refused_at_the_doctype(tmp_path, doctype, fragment):
    text = flat_file(B0 + T_IDENTITY + O_HALF + R0)
    text = text.replace('<?xml version="1.0"?>', '<?xml version="1.0"?>\n<!-- a comment -->\n')
    text = text.replace("<pomdpx ", doctype + "\n<pomdpx ", 1)
    error = refused(tmp_path, text)
    assert fragment in error.message and "entity declarations are refused" in error.message
    assert (error.location.line, error.location.column) == (3, 1)


@pytest.mark.parametrize(
    ("data", "fragment"),
    [
        (b"", "not an XML file (it is an empty file)"),
        (b"  \n\n", "not an XML file (it is a blank file)"),
        (b"PK\x03\x04\x14\x00\x00\x00", "not an XML file (it is a zip archive)"),
        (b"\x7fELF\x02\x01\x01\x00\x00", "not an XML file (it is binary data)"),
        (b"discount: 0.95\nstates: 2\n", "it is text that does not start with '<'"),
        (b"<!-- x -->\nstates: 2\n", "not an XML file (syntax error before the first element)"),
        (b"<?xml version='1.0' encoding='nope'?><pomdpx/>", "encoding cannot be read"),
    ],
    ids=["empty", "blank", "zip", "binary", "text", "text-after-comment", "unknown-encoding"],
)
def test_bytes_that_are_not_xml_say_what_they_are(tmp_path, data, fragment):
    error = refused(tmp_path, data)
    assert fragment in error.message
    assert error.location.line >= 1


def test_a_utf16_file_with_its_byte_order_mark_is_xml():
    text = '<?xml version="1.0" encoding="UTF-16"?><a><b>hi</b></a>'
    assert parse_text(text.encode("utf-16"), "u.xml").child("b").text == "hi"
