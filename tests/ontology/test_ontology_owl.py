"""The generated OWL file: round trip through owlready2, and plain owlready2 queries."""

import owlready2
import pytest

from ontology import OWL_FILE, load_knowledge_base, load_source
from ontology.build import describe, differences, main
from ontology.owl import ONTOLOGY_IRI, read_owl, write_owl


@pytest.fixture
def world():
    w = owlready2.World()
    yield w
    w.close()


def test_round_trip_keeps_classes_instances_and_parameters(tmp_path):
    source = load_source()
    path = tmp_path / "blocks.owl"
    write_owl(source, path)
    again = read_owl(path)
    assert describe(again) == describe(source)
    write_owl(again, tmp_path / "twice.owl")
    assert describe(read_owl(tmp_path / "twice.owl")) == describe(source)


#: The owlready2 release that wrote the committed file; another one may order RDF/XML
#: differently, so byte equality is only checked with it (the semantic --check always runs).
WRITTEN_WITH = "0.51"


def test_committed_owl_file_is_in_sync_with_its_source():
    assert main(["--check"]) == 0


@pytest.mark.skipif(
    owlready2.VERSION != WRITTEN_WITH,
    reason=f"byte layout is owlready2 {WRITTEN_WITH}'s; this is {owlready2.VERSION}",
)
def test_committed_owl_file_is_regenerated_identically(tmp_path):
    regenerated = tmp_path / "pomdpc.owl"
    assert main(["-o", str(regenerated)]) == 0
    assert regenerated.read_bytes() == OWL_FILE.read_bytes(), "run: python -m ontology.build"


def test_check_reports_a_stale_file(tmp_path, capsys):
    kb = load_source().with_parameter("Introduction0", "successProbability", 0.5)
    stale = tmp_path / "stale.owl"
    write_owl(kb, stale)
    assert main(["--check", "-o", str(stale)]) == 1
    assert "'Introduction0' differs" in capsys.readouterr().err


def test_plain_owlready2_sees_classes_individuals_and_typed_values(world):
    onto = world.get_ontology(OWL_FILE.as_uri()).load()
    assert onto.base_iri == ONTOLOGY_IRI
    assert onto.Dialog in onto.Introduction.is_a
    assert onto.Introduction0 in onto.Introduction.instances()
    assert onto.Introduction0.successProbability == 0.8
    assert isinstance(onto.Introduction0.successProbability, float)
    assert onto.UnknownOperator0.inheritsFrom is onto.Operator0
    interactions = {i.name for i in onto.search(type=onto.Interaction)}
    assert {"Introduction0", "WishRequest0", "Farewell0"} <= interactions
    sparql = list(world.sparql(f"SELECT ?x WHERE {{ ?x a/rdfs:subClassOf* <{ONTOLOGY_IRI}Peer> }}"))
    assert {row[0].name for row in sparql} >= {"Operator0", "UnknownOperator0"}


def test_numbers_are_xsd_double_so_strict_parsers_accept_them():
    text = OWL_FILE.read_text(encoding="utf-8")
    assert "XMLSchema#decimal" not in text
    assert 'rdf:datatype="http://www.w3.org/2001/XMLSchema#double">0.8<' in text


def test_a_stale_cache_is_not_served(tmp_path):
    path = tmp_path / "kb.owl"
    write_owl(load_source(), path)
    first = load_knowledge_base(path)
    write_owl(load_source().with_parameter("Cup0", "graspProbability", 0.5), path)
    import os

    os.utime(path, (path.stat().st_atime, path.stat().st_mtime + 5))
    assert load_knowledge_base(path).resolve("Cup0").value("graspProbability") == 0.5
    assert differences(first, load_knowledge_base(path))
