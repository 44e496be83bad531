"""The ontology of building blocks: classes, instances, inheritance, and its OWL file.

Authoring: the readable source is YAML (``ontology/classes.yaml`` for the class taxonomy and
rules, ``building_blocks/*.yaml`` for the instances and their numbers);
``python -m ontology.build`` generates ``ontology/pomdpc.owl`` (RDF/XML, opens in Protégé) and
``python -m ontology.build --check`` fails when the committed file is out of date. The
compiler reads the ``.owl`` file through owlready2 (:func:`load_knowledge_base`).

Examples
--------
>>> kb = load_knowledge_base()
>>> kb.class_of("Introduction0"), kb.resolve("Introduction0").value("successProbability")
('Introduction', 0.8)
"""

from __future__ import annotations

import os
from pathlib import Path

from ontology.kb import KnowledgeBase, ResolvedInstance, ResolvedParameter
from ontology.owl import read_owl
from ontology.source import read_classes, read_instances

ONTOLOGY_DIR = Path(__file__).resolve().parent
#: The class taxonomy (source of the generated OWL file).
CLASSES_FILE = ONTOLOGY_DIR / "classes.yaml"
#: The knowledge base's instances (source of the generated OWL file).
BLOCKS_DIR = ONTOLOGY_DIR.parent / "building_blocks"
#: The generated ontology the compiler reads.
OWL_FILE = ONTOLOGY_DIR / "pomdpc.owl"

_cache: dict[tuple[str, float], KnowledgeBase] = {}


def load_knowledge_base(path: str | os.PathLike[str] | None = None) -> KnowledgeBase:
    """Load the knowledge base from an OWL file (default: the project's ``pomdpc.owl``).

    Parameters
    ----------
    path : path-like, optional
        An ``.owl`` file written by ``python -m ontology.build`` (or edited in Protégé).

    Returns
    -------
    KnowledgeBase
        Cached per file and modification time (the object is never mutated).

    Examples
    --------
    >>> "LabRegC" in load_knowledge_base().instances
    True
    """
    file = Path(path) if path is not None else OWL_FILE
    key = (str(file.resolve()), file.stat().st_mtime if file.exists() else 0.0)
    if key not in _cache:
        _cache[key] = read_owl(file)
    return _cache[key]


def load_source() -> KnowledgeBase:
    """The knowledge base read from its YAML source (what ``ontology.build`` writes to OWL)."""
    instances = [i for f in sorted(BLOCKS_DIR.glob("*.yaml")) for i in read_instances(f)]
    return KnowledgeBase(read_classes(CLASSES_FILE), instances)


__all__ = [
    "BLOCKS_DIR",
    "CLASSES_FILE",
    "OWL_FILE",
    "KnowledgeBase",
    "ResolvedInstance",
    "ResolvedParameter",
    "load_knowledge_base",
    "load_source",
]
