"""Point-based POMDP solvers over :class:`compiler.model.Model`, returning a ``Policy``.

Solvers read only the IR (``compiler.model`` and ``compiler.space``); they never import the
compiler's upper tier or the ontology.
"""

from .policy import AlphaVectorPolicy, BoundsHistory, Policy
from .solve import METHODS, solve

__all__ = ["METHODS", "AlphaVectorPolicy", "BoundsHistory", "Policy", "solve"]
