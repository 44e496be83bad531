"""The knowledge base's instances: documented, complete, and reusable."""

import pytest

from building_blocks import BLOCK_FILES, DATA_DIR
from ontology import load_source
from ontology.source import read_instances

KB = load_source()
BLOCKS = [name for name in KB.instances if KB.resolve(name).is_a("BuildingBlock")]


def test_every_block_file_is_in_the_knowledge_base():
    names = {i.name for f in BLOCK_FILES for i in read_instances(f)}
    assert names == set(KB.instances)
    assert {f.name for f in BLOCK_FILES} >= {
        "hri.yaml",
        "navigation.yaml",
        "manipulation.yaml",
        "perception.yaml",
    }


@pytest.mark.parametrize("name", BLOCKS)
def test_every_block_says_where_its_numbers_come_from(name):
    chain = KB.instance_chain(name)
    assert any(KB.instances[n].source for n in chain), f"{name} has no 'source'"
    text = " ".join(KB.instances[n].source for n in chain)
    assert "seed 002" in text or "assumption" in text or "modelling choice" in text


@pytest.mark.parametrize("name", BLOCKS)
def test_every_block_is_complete_without_rule_arguments(name):
    """Nothing a block needs is left unset: only rule arguments (peer, target, ...) vary."""
    assert KB.resolve(name).missing == ()


def test_tables_that_instances_name_exist():
    for name in KB.instances:
        table = KB.resolve(name).parameters.get("confusionTable")
        if table is not None and table.value:
            assert (DATA_DIR.parent / table.value).is_file(), name


def test_seed_values_are_kept():
    assert KB.resolve("Introduction0").value("successProbability") == 0.8  # seed 002 IV.D
    calls = KB.resolve("Introduction1")
    assert calls.supplier("successProbability") == "Introduction1"
    assert calls.parameters["successProbability"].overrides == ("Introduction0",)


def test_shares_of_answers_sum_to_one():
    for name in KB.instances_of("DestinationRequest"):
        answers = KB.resolve(name).value("answers")
        assert sum(a["share"] for a in answers.values()) == pytest.approx(1.0), name
