"""The upper tier: rules over knowledge-base instances expanded into lower-tier ops.

Rules such as ``[Introduction0, LabRegC, "*", UnknownOperator0]`` (:mod:`compiler.upper.rules`)
name ontology instances (:mod:`compiler.upper.knowledge`); their classes' op templates
(:mod:`compiler.upper.template`, :mod:`compiler.upper.instantiate`) and similarity metrics
(:mod:`compiler.upper.similarity`, :mod:`compiler.upper.perception`) become ops
(:mod:`compiler.upper.expand`). Only :mod:`compiler.pipeline` calls this tier.
"""
