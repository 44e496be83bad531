"""Knowledge-base resolution: inheritance, single-parameter override, provenance, errors."""

import pytest

from compiler.errors import OntologyError
from ontology import load_knowledge_base, load_source
from ontology.kb import KnowledgeBase
from ontology.source import parse_classes, parse_instances

CLASSES = """
Block: {parameters: {cost: {type: number, default: 1}}}
Interaction: {parent: Block, parameters: {p: {type: probability}, action: {type: name}}}
Introduction: {parent: Interaction, parameters: {cost: {type: number, default: 2}}}
Peer: {parameters: {engagement: {type: number, default: 1}}}
"""


def kb_of(instances: str, classes: str = CLASSES) -> KnowledgeBase:
    return KnowledgeBase(parse_classes(classes, "c.yaml"), parse_instances(instances, "i.yaml"))


def test_override_changes_only_the_parameters_it_sets():
    kb = kb_of(
        """
        Intro0: {class: Introduction, parameters: {p: 0.8, action: greet}}
        Intro1: {inherits: Intro0, parameters: {p: 0.6}}
        """
    )
    base, child = kb.resolve("Intro0"), kb.resolve("Intro1")
    assert child.value("p") == 0.6 and child.supplier("p") == "Intro1"
    assert child.parameters["p"].overrides == ("Intro0",)
    assert child.value("action") == "greet" and child.supplier("action") == "Intro0"
    assert child.value("cost") == base.value("cost") == 2.0
    assert child.supplier("cost") == "class Introduction"  # the subclass default wins
    assert kb.class_of("Intro1") == "Introduction" and child.is_a("Block")


def test_missing_parameters_are_reported_not_invented():
    resolved = kb_of("Intro0: {class: Introduction}").resolve("Intro0")
    assert set(resolved.missing) == {"p", "action"}
    assert "p" not in resolved.parameters


def test_instance_inheritance_cycle_is_an_ontology_error():
    with pytest.raises(OntologyError, match=r"instance inheritance cycle: A -> B -> C -> A"):
        kb_of(
            """
            A: {class: Introduction, inherits: B}
            B: {inherits: C}
            C: {inherits: A}
            """
        )


def test_class_cycle_and_unknown_parent_are_located():
    with pytest.raises(OntologyError, match="class inheritance cycle") as err:
        kb_of("A0: {class: A}", "A: {parent: B}\nB: {parent: A}\n")
    assert err.value.location.file == "c.yaml"
    with pytest.raises(OntologyError, match="unknown parent class 'Interactoin'") as err:
        kb_of("Peer0: {class: Peer}", CLASSES + "Farewell: {parent: Interactoin}\n")
    assert err.value.hint == "did you mean 'Interaction'?"


def test_undeclared_parameter_gets_a_did_you_mean_hint_and_line():
    with pytest.raises(OntologyError, match="has no parameter 'sucess'") as err:
        kb_of("Intro0:\n  class: Introduction\n  parameters: {sucess: 0.8}\n")
    assert err.value.hint == "did you mean 'p'?" or "expected one of" in err.value.hint
    assert (err.value.location.line, err.value.location.column) == (3, 16)


def test_types_and_ranges_are_checked():
    with pytest.raises(OntologyError, match="probability and must lie in"):
        kb_of("Intro0: {class: Introduction, parameters: {p: 1.5}}")
    with pytest.raises(OntologyError, match="must be a number"):
        kb_of("Intro0: {class: Introduction, parameters: {p: high}}")


def test_parent_instance_of_an_unrelated_class_is_refused():
    with pytest.raises(OntologyError, match="cannot inherit from 'Peer0' of class 'Peer'"):
        kb_of(
            """
            Peer0: {class: Peer}
            Intro0: {class: Introduction, inherits: Peer0}
            """
        )


def test_with_parameter_is_a_new_knowledge_base():
    kb = kb_of("Intro0: {class: Introduction, parameters: {p: 0.8, action: greet}}")
    changed = kb.with_parameter("Intro0", "p", 0.5)
    assert changed.resolve("Intro0").value("p") == 0.5
    assert kb.resolve("Intro0").value("p") == 0.8


def test_project_knowledge_base_has_the_papers_hierarchy():
    kb = load_knowledge_base()
    assert kb.ancestors("Introduction")[:3] == ("Introduction", "Dialog", "Interaction")
    assert kb.ancestors("UnknownOperator") == ("UnknownOperator", "Operator", "Peer")
    assert kb.ancestors("Region") == ("Region", "Location")
    for cls in (
        "Drive",
        "Fetch",
        "Deliver",
        "SpeechRecognition",
        "ActivityRecognition",
        "Localisation",
        "Attention",
        "Leaving",
        "Pointing",
        "WishRequest",
        "Farewell",
    ):
        assert "BuildingBlock" in kb.ancestors(cls), cls
    intro = kb.resolve("Introduction0")
    assert intro.value("successProbability") == 0.8  # seed 002 IV.D
    unknown = kb.resolve("UnknownOperator0")
    assert unknown.supplier("engagement") == "UnknownOperator0"
    assert unknown.supplier("responsiveness") == "Operator0"


def test_owl_file_matches_its_yaml_source():
    from ontology.build import differences

    assert differences(load_source(), load_knowledge_base()) == []
