"""The upper tier: rules over knowledge-base instances expanded into lower-tier ops.

Rules such as ``[Introduction0, LabRegC, "*", UnknownOperator0]`` (:mod:`compiler.upper.rules`)
name ontology instances; their classes' op templates (:mod:`compiler.upper.template`) and
similarity metrics (:mod:`compiler.upper.similarity`) become ops
(:mod:`compiler.upper.expand`).
"""
