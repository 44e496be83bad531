"""Issue 11: a model or policy file that is not what its name says is one located error saying
what it is (``.pomdp``, ``.npz`` models and policies, ``.policy``), and ``.npz`` models go
through the checker like every other reader."""

import numpy as np
import pytest

from compiler.errors import ModelFileError
from compiler.formats.cassandra.file import read as read_pomdp
from compiler.formats.cassandra.file import write as write_pomdp
from compiler.io import load_model
from compiler.ir.check import load_npz
from compiler.ir.examples import tiger
from compiler.ir.model import Model, describe_content
from solver.policy.alpha import AlphaVectorPolicy
from solver.policy.files import load_policy

POLICY_XML = """<?xml version="1.0" encoding="ISO-8859-1"?>
<Policy version="0.1" type="value" model="tiger">
<AlphaVector vectorLength="2" numObsValue="1" numVectors="1">
<Vector action="0" obsValue="0">1.0 2.0 </Vector>
</AlphaVector>
</Policy>
"""


def refused(read, path):
    with pytest.raises(ModelFileError) as caught:
        read(path)
    assert caught.value.location is not None and caught.value.location.file == str(path)
    return caught.value


@pytest.mark.parametrize(
    ("data", "kind"),
    [
        (b"", "an empty file"),
        (b" \n", "a blank file"),
        (b"PK\x05\x06" + bytes(18), "a zip archive"),
        ("discount: 0.9".encode("utf-16"), "UTF-16 text"),
        ("x".encode("utf-32"), "UTF-32 text"),
        (b"\x89PNG\r\n\x1a\n\x00\x00", "binary data"),
        (b"caf\xc3\xa9 " * 2000, "text"),  # a UTF-8 character cut by the 4 KiB sample
    ],
)
def test_describe_content(data, kind):
    assert describe_content(data[:4096]) == kind


@pytest.mark.parametrize(
    ("data", "fragment"),
    [
        (b"", "not a .pomdp file (it is an empty file)"),
        (b"\x7fELF\x02\x01\x01\x00" * 8, "not a .pomdp file (it is binary data)"),
        ("discount: 0.9\n".encode("utf-16"), "not a .pomdp file (it is UTF-16 text)"),
        (b"PK\x03\x04\x14\x00", "it is a zip archive"),
    ],
    ids=["empty", "binary", "utf16", "zip"],
)
def test_a_pomdp_file_that_is_no_text_says_what_it_is(tmp_path, data, fragment):
    path = tmp_path / "m.pomdp"
    path.write_bytes(data)
    error = refused(read_pomdp, path)
    assert fragment in error.message
    assert (error.location.line, error.location.column) == (1, 1)


def test_npz_model_kinds(tmp_path):
    text = tmp_path / "text.npz"
    text.write_text("discount: 0.95")
    assert "(it is text, not a .npz zip archive)" in refused(load_npz, text).message
    policy = tmp_path / "policy.npz"
    AlphaVectorPolicy(np.zeros((1, 2)), [0]).save(policy)
    assert (
        refused(load_npz, policy).message == "not a pomdpc model file (it is a pomdpc policy file)"
    )
    foreign = tmp_path / "foreign.npz"
    np.savez(foreign, x=np.arange(3))
    assert "without its header" in refused(load_npz, foreign).message
    good = tmp_path / "tiger.npz"
    tiger().save(good)
    cut = tmp_path / "cut.npz"
    cut.write_bytes(good.read_bytes()[:-40])
    assert "a damaged .npz" in refused(load_npz, cut).message
    broken = tmp_path / "indices.npz"
    with np.load(good) as arrays:
        changed = {name: arrays[name] for name in arrays.files}
    changed["T0_indices"] = changed["T0_indices"] + 5  # columns past the last state
    np.savez(broken, **changed)
    assert "a damaged pomdpc model file" in refused(load_npz, broken).message


def test_npz_models_are_checked_exactly_unless_converted_from_a_typed_file(tmp_path):
    m = tiger()
    m.b0 = np.array([0.5, 0.5 + 5e-6])  # within the typed tolerance, not the exact one
    ours = tmp_path / "ours.npz"
    m.save(ours)
    assert "the initial belief sums to 1.000005" in refused(load_model, ours).message
    m.metadata = {"format": "pomdp", "source": "typed.pomdp"}
    converted = tmp_path / "converted.npz"
    m.save(converted)
    assert load_model(converted).b0.sum() == pytest.approx(1.000005)


def test_a_pomdp_file_with_an_empty_row_converts_and_loads_back(tmp_path):
    """mini-hall2's quirk survives conversion: the .npz keeps the typed file's leniency."""
    m = Model(
        tiger().states,
        tiger().actions,
        tiger().observations,
        [np.array([[1.0, 0.0], [0.0, 0.0]])] * 3,
        [np.full((2, 2), 0.5)] * 3,
        np.zeros((2, 3)),
        [1.0, 0.0],
        0.95,
    )
    source = tmp_path / "m.pomdp"
    write_pomdp(m, source)
    with pytest.warns(UserWarning, match="no outgoing transitions"):
        read = load_model(source)
    read.save(tmp_path / "m.npz")
    assert load_model(tmp_path / "m.npz").allclose(read)


@pytest.mark.parametrize(
    ("name", "data", "fragment"),
    [
        ("p.npz", b"vectors: 1 2", "not a pomdpc policy file (it is text, not a .npz zip archive)"),
        ("p.npz", b"", "not a pomdpc policy file (it is an empty file, not a .npz zip archive)"),
        ("p.npz", b"PK\x03\x04garbage", "not a pomdpc policy file (a damaged .npz"),
        ("p.policy", b"", "not an XML file (it is an empty file)"),
        ("p.policy", b"1.0 2.0\n", "not an XML file (it is text that does not start with '<')"),
        ("p.policy", b"PK\x03\x04\x14\x00", "is it a pomdpc .npz policy? name it .npz"),
        (
            "p.policy",
            POLICY_XML.replace(
                "<Policy ", '<!DOCTYPE Policy [<!ENTITY x SYSTEM "file:///etc/passwd">]>\n<Policy '
            )
            .replace("1.0 2.0", "&x; 2.0")
            .encode(),
            "the <!DOCTYPE> declares the external entity 'x' (SYSTEM 'file:///etc/passwd')",
        ),
        (
            "p.policy",
            POLICY_XML.replace("ISO-8859-1", "ISO0-1").encode(),
            "the XML declaration's encoding cannot be read",
        ),
    ],
    ids=["npz-text", "npz-empty", "npz-damaged", "empty", "text", "zip", "entity", "encoding"],
)
def test_a_policy_file_that_is_not_what_its_name_says(tmp_path, name, data, fragment):
    path = tmp_path / name
    path.write_bytes(data)
    error = refused(load_policy, path)
    assert fragment in error.format()


def test_a_model_npz_given_as_a_policy(tmp_path):
    path = tmp_path / "model.npz"
    tiger().save(path)
    assert refused(load_policy, path).message == (
        "not a pomdpc policy file (it is a pomdpc model file)"
    )


def test_the_entity_is_located_at_the_doctype_of_the_policy(tmp_path):
    path = tmp_path / "p.policy"
    text = POLICY_XML.replace(
        "<Policy ", '<!-- <!DOCTYPE> -->\n<!DOCTYPE Policy [<!ENTITY a "b">]>\n<Policy '
    )
    path.write_text(text)
    error = refused(load_policy, path)
    assert (error.location.line, error.location.column) == (3, 1)
