"""Point-based POMDP solvers over :class:`compiler.ir.model.Model`, returning a ``Policy``.

Solvers read only the IR (``compiler.ir.model`` and ``compiler.ir.space``); they never import the
compiler's upper tier or the ontology.
"""

from solver.policy.alpha import AlphaVectorPolicy, BoundsHistory, Policy
from solver.solve import METHODS, solve

__all__ = ["METHODS", "AlphaVectorPolicy", "BoundsHistory", "Policy", "solve"]
