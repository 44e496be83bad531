"""The line-aware YAML layer: locations, raw names, refused constructs, and agreement with
``yaml.safe_load`` on any plain data (hypothesis)."""

import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from compiler.errors import ScenarioError
from compiler.yaml_lines import load_yaml, parse_yaml

TEXT = """\
name: tiger
ops:
  - function: set
    params: {value: 0.5}
"""


def test_every_node_knows_its_line_and_column():
    root = parse_yaml(TEXT, "t.yaml")
    op = root["ops"].items()[0]
    assert str(op.location) == "t.yaml:3:5"
    assert str(op["params"]["value"].location) == "t.yaml:4:21"
    assert str(root.key_locations["ops"]) == "t.yaml:2:1"


def test_scalars_keep_their_raw_text():
    node = parse_yaml("[on, 007, 1e3, ~]")
    assert [n.text for n in node.items()] == ["on", "007", "1e3", "~"]
    assert [n.value for n in node.items()] == [True, 7, "1e3", None]


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("a: 1\nb: 2\na: 3\n", "f.yaml:3:1: error: duplicate key 'a' (first written at line 1)"),
        ("x: !!python/name:os.system\n", "f.yaml:1:4: error: unsupported YAML tag"),
        ("base: &b {p: 1}\nuse:\n  <<: *b\n", "f.yaml:3:3: error: merge keys ('<<')"),
        ("? [1, 2]\n: x\n", "f.yaml:1:3: error: a mapping key must be a plain name"),
        ("", "f.yaml:1:1: error: the file is empty"),
        ("a: [1\n", "f.yaml:2:1: error: YAML syntax error"),
    ],
)
def test_refused_documents(text, message):
    with pytest.raises(ScenarioError) as info:
        parse_yaml(text, "f.yaml")
    assert str(info.value).startswith(message)


def test_missing_and_unreadable_files(tmp_path):
    with pytest.raises(ScenarioError, match="no such file"):
        load_yaml(tmp_path / "none.yaml")
    with pytest.raises(ScenarioError, match="is a directory"):
        load_yaml(tmp_path)
    binary = tmp_path / "bin.yaml"
    binary.write_bytes(b"name: \xff\xfe\n")
    with pytest.raises(ScenarioError, match="not UTF-8"):
        load_yaml(binary)


def test_checked_conversions_name_the_field():
    root = parse_yaml("p: 1.5\nq: .nan\nn: [a]\nb: yes\n", "f.yaml")
    with pytest.raises(ScenarioError, match=r"f.yaml:1:4: error: p must lie in \[0, 1\], not 1.5"):
        root["p"].as_number("p", 0.0, 1.0)
    with pytest.raises(ScenarioError, match="f.yaml:2:4: error: q is NaN"):
        root["q"].as_number("q")
    with pytest.raises(ScenarioError, match="n must be a name, not a sequence"):
        root["n"].as_name("n")
    assert root["b"].as_bool("b") is True
    with pytest.raises(ScenarioError, match="unknown key 'pp' in it .did you mean 'p'"):
        parse_yaml("pp: 1").check_keys(["p", "q"], "it")


scalars = (
    st.none()
    | st.booleans()
    | st.integers(-(10**6), 10**6)
    | st.floats(allow_nan=False, allow_infinity=False, width=32)
    | st.text(st.characters(codec="utf-8", exclude_categories=("Cs", "Cc")), max_size=8)
)
keys = st.text(st.characters(min_codepoint=97, max_codepoint=122), min_size=1, max_size=6)
documents = st.recursive(
    scalars,
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(keys, inner, max_size=4),
    max_leaves=12,
)


@settings(max_examples=150, deadline=None)
@given(documents, st.booleans())
def test_plain_data_reads_as_safe_load_reads_it(data, flow_style):
    text = yaml.safe_dump(data, default_flow_style=flow_style, allow_unicode=True)
    root = parse_yaml(text, "f.yaml")
    assert root.to_python() == yaml.safe_load(text)
    lines = text.count("\n") + 1
    assert 1 <= root.location.line <= lines
