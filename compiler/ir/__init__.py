"""The ground floor: the IR every tier reads and writes (numpy and scipy only).

:class:`~compiler.ir.model.Model` is a flat POMDP over :class:`~compiler.ir.space.FactoredSpace`
state, action and observation spaces. Nothing here imports the scenario, upper or lower tier,
the formats, the solvers or the ontology.
"""

from compiler.ir.model import Model
from compiler.ir.space import FactoredSpace, Variable

__all__ = ["FactoredSpace", "Model", "Variable"]
