"""pomdpc compiler: scenario YAML and building blocks to flat POMDP matrices.

The public IR is :class:`compiler.ir.model.Model` over :class:`compiler.ir.space.FactoredSpace`;
:func:`compiler.io.load_model` and :func:`compiler.io.save_model` read and write every format.
"""

from compiler.errors import Location, ModelFileError, PomdpcError, PomdpcWarning, ScenarioError
from compiler.ir.model import Model, belief_update, expected_reward
from compiler.ir.space import FactoredSpace, Variable

__all__ = [
    "FactoredSpace",
    "Location",
    "Model",
    "ModelFileError",
    "PomdpcError",
    "PomdpcWarning",
    "ScenarioError",
    "Variable",
    "belief_update",
    "expected_reward",
]
