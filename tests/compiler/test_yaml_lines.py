"""The line-aware YAML layer: locations, raw names, refused constructs, and agreement with
``yaml.safe_load`` on any plain data (hypothesis)."""

import subprocess
import sys
import time

import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from compiler.errors import ScenarioError
from compiler.yaml_lines import load_yaml, parse_yaml
from tests.conftest import PROJECT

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


# -- loading limits (docs/limits.md) -------------------------------------------------------------
#: A "billion laughs": 9 levels of 9 aliases expand to 9^9 scalars from 342 bytes.
BILLION_LAUGHS = '"lol"'.join(["a: &a [", ",", ",", ",", ",", ",", ",", ",", ",", "]\n"]) + "".join(
    f"{b}: &{b} [{','.join([f'*{a}'] * 9)}]\n" for a, b in zip("abcdefgh", "bcdefghi", strict=True)
)


def test_an_alias_bomb_is_refused_at_the_alias_that_crosses_the_limit():
    with pytest.raises(ScenarioError) as caught:
        parse_yaml(BILLION_LAUGHS, "bomb.yaml")
    message = str(caught.value)
    assert message.startswith("bomb.yaml:6:8: error: the document expands to more than 100000")
    assert "POMDPC_MAX_YAML_NODES" in message


def test_aliases_count_at_their_expanded_size_and_the_limit_can_be_raised(monkeypatch):
    text = "a: &a [x, x, x]\nb: [*a, *a, *a]\n"
    assert parse_yaml(text, max_nodes=18).to_python()["b"] == [["x"] * 3] * 3
    with pytest.raises(ScenarioError, match=r"2:13: error: .* more than 17 YAML nodes"):
        parse_yaml(text, max_nodes=17)
    monkeypatch.setenv("POMDPC_MAX_YAML_NODES", "17")
    with pytest.raises(ScenarioError, match="more than 17 YAML nodes"):
        parse_yaml(text)
    monkeypatch.setenv("POMDPC_MAX_YAML_NODES", "many")
    with pytest.raises(ScenarioError, match="POMDPC_MAX_YAML_NODES must be a positive integer"):
        parse_yaml(text)


def test_deep_nesting_is_refused_before_python_recursion_runs_out(monkeypatch):
    with pytest.raises(ScenarioError, match=r"f.yaml:1:101: error: collections nest more than 100"):
        parse_yaml("[" * 20000, "f.yaml")
    assert parse_yaml("[" * 100 + "]" * 100).is_sequence
    monkeypatch.setenv("POMDPC_MAX_YAML_DEPTH", "3")
    with pytest.raises(ScenarioError, match="more than 3 deep"):
        parse_yaml("a: {b: {c: [1]}}")


def test_aliases_cannot_nest_past_the_depth_limit_or_into_themselves():
    text = "a: &a [[1]]\nb: [[*a]]\n"
    with pytest.raises(ScenarioError, match=r"2:6: error: collections nest more than 4 deep"):
        parse_yaml(text, max_depth=4)
    assert parse_yaml(text, max_depth=5)["b"].to_python() == [[[[1]]]]
    with pytest.raises(ScenarioError, match="1:5: error: this alias repeats a value it is part of"):
        parse_yaml("&a [*a]")
    with pytest.raises(ScenarioError, match="undefined alias 'b'"):
        parse_yaml("a: *b")


CLI = "import sys; from compiler.cli import main; sys.exit(main(sys.argv[1:]))"
#: Runs the CLI as its only child and prints the child's peak RSS (KiB) after it ends, so the
#: measure is not mixed with other children of the test process.
MEASURED = (
    "import resource, subprocess, sys\n"
    f"done = subprocess.run([sys.executable, '-c', {CLI!r}, *sys.argv[1:]])\n"
    "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)\n"
    "sys.exit(done.returncode)\n"
)


@pytest.mark.parametrize(
    ("text", "message"),
    [(BILLION_LAUGHS, "more than 100000 YAML nodes"), ("[" * 20000, "nest more than 100 deep")],
    ids=["alias_bomb", "deep_nesting"],
)
def test_a_loading_bomb_compile_ends_fast_and_small(tmp_path, text, message):
    """The CLI refuses it within 5 s and 500 MB (peak RSS of the child process)."""
    bomb = tmp_path / "bomb.yaml"
    bomb.write_text(text)
    start = time.monotonic()
    done = subprocess.run(
        [sys.executable, "-c", MEASURED, "compile", str(bomb), "-o", str(tmp_path / "o.npz")],
        capture_output=True,
        text=True,
        timeout=60,
        cwd=PROJECT,
    )
    elapsed = time.monotonic() - start
    assert done.returncode == 2, done.stderr
    assert message in done.stderr and "Traceback" not in done.stderr
    assert elapsed < 5.0
    assert int(done.stdout.split()[-1]) < 500 * 1024  # peak KiB of the CLI process


# -- the one rule for numbers ----------------------------------------------------------------------
@pytest.mark.parametrize(
    ("text", "message"),
    [
        ('p: "0.5"', r"1:4: error: p must be a number, not the text '0.5' \(drop the quotes"),
        ("p: '1e-3'", r"p must be a number, not the text '1e-3' \(drop the quotes: write 1e-3\)"),
        ("p: nan", r"p is NaN \(write a number in \[0, 1\]\)"),
        ('p: "inf"', r"not the text 'inf' \(a number must be finite\)"),
        ("p: .inf", r"p is infinite \(write a number in \[0, 1\]\)"),
        ("p: .NaN", r"p is NaN"),
        ("p: 1" + "0" * 400, r"p is too large \(401 digits\)"),
        ("p: -0.5", r"p must lie in \[0, 1\], not -0.5"),
        ("p: [0.5]", r"p must be a number, not a sequence"),
    ],
)
def test_a_number_is_written_as_a_finite_number_in_range(text, message):
    with pytest.raises(ScenarioError, match=message):
        parse_yaml(text)["p"].as_number("p", 0.0, 1.0)


def test_a_plain_number_yaml_reads_as_text_is_the_number_it_reads_as():
    assert parse_yaml("p: 1e-3")["p"].as_number("p", 0.0, 1.0) == 0.001


def test_half_open_ranges_and_positive_numbers_are_named():
    with pytest.raises(ScenarioError, match=r"must lie in \[0, inf\), not -1"):
        parse_yaml("-1").as_number("x", 0.0)
    with pytest.raises(ScenarioError, match="x must be greater than 0, not 0"):
        parse_yaml("0").as_number("x", positive=True)


def test_number_text_is_refused_where_names_and_numbers_mix():
    parse_yaml("[identity, {a: 0.5, b: [1, 2]}, uniform]").check_number_text("factors")
    with pytest.raises(ScenarioError, match=r"1:15: error: .*'0.5' \(drop the quotes"):
        parse_yaml('{a: {b: 1, c: "0.5"}}').check_number_text("factors")
    with pytest.raises(ScenarioError, match="1:5: error: factors is infinite$"):
        parse_yaml("{a: .inf}").check_number_text("factors")


def test_a_depth_raised_past_python_recursion_is_still_a_located_error():
    with pytest.raises(
        ScenarioError, match="f.yaml: error: the document nests too deep for Python"
    ):
        parse_yaml("[" * 20000 + "]" * 20000, "f.yaml", max_depth=10**6)
