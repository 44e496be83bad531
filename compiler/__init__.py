"""pomdpc compiler: scenario YAML and building blocks to flat POMDP matrices.

The public IR is :class:`compiler.ir.model.Model` over :class:`compiler.ir.space.FactoredSpace`;
:func:`compile_file` (:mod:`compiler.pipeline`) compiles a scenario, :func:`load_model` and
:func:`save_model` (:mod:`compiler.io`) read and write every format.

Every name is re-exported lazily (PEP 562 module ``__getattr__``, as scipy
does): importing :mod:`compiler` loads neither numpy nor scipy, so the ``pomdpc`` console script
(``compiler.cli:main``, whose import runs this file first) reaches ``main`` at once and can set
up its Ctrl-C handling before anything heavy is imported; importing :mod:`compiler.ir` does not
load the scenario, upper or lower tier, the formats or the ontology.

Examples
--------
>>> from compiler import Model, compile_file, load_model, save_model
>>> compile_file.__module__, load_model.__module__
('compiler.pipeline', 'compiler.io')
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:  # what the lazy names are, for type checkers and editors
    from compiler.errors import Location, ModelFileError, PomdpcError, PomdpcWarning, ScenarioError
    from compiler.io import load_model, save_model
    from compiler.ir.belief import update as belief_update
    from compiler.ir.model import Model, expected_reward
    from compiler.ir.space import FactoredSpace, Variable
    from compiler.pipeline import compile_file, compile_scenario, compile_text

#: Names of the errors (:mod:`compiler.errors`: difflib, dataclasses), imported on first use.
ERROR_NAMES = ("Location", "ModelFileError", "PomdpcError", "PomdpcWarning", "ScenarioError")
#: Names of the IR (:mod:`compiler.ir`, numpy and scipy), imported on first use.
MODEL_NAMES = ("Model", "expected_reward")
SPACE_NAMES = ("FactoredSpace", "Variable")
#: ``belief_update`` is :func:`compiler.ir.belief.update` under a name that says what it updates.
BELIEF_NAMES = {"belief_update": "update"}
#: Names of the pipeline (:mod:`compiler.pipeline`), imported on first use.
PIPELINE_NAMES = ("compile_file", "compile_scenario", "compile_text")
#: Names of the readers and writers (:mod:`compiler.io`), imported on first use.
IO_NAMES = ("load_model", "save_model")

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
    "compile_file",
    "compile_scenario",
    "compile_text",
    "expected_reward",
    "load_model",
    "save_model",
]


def __getattr__(name: str) -> object:
    """The lazily re-exported names: imports their module on first use (PEP 562)."""
    if name in ERROR_NAMES:
        from compiler import errors

        value = getattr(errors, name)
    elif name in MODEL_NAMES:
        from compiler.ir import model

        value = getattr(model, name)
    elif name in SPACE_NAMES:
        from compiler.ir import space

        value = getattr(space, name)
    elif name in BELIEF_NAMES:
        from compiler.ir import belief

        value = getattr(belief, BELIEF_NAMES[name])
    elif name in PIPELINE_NAMES:
        from compiler import pipeline

        value = getattr(pipeline, name)
    elif name in IO_NAMES:
        from compiler import io

        value = getattr(io, name)
    else:
        raise AttributeError(f"module 'compiler' has no attribute {name!r}")
    globals()[name] = value  # later look-ups skip this function
    return value


def __dir__() -> list[str]:
    """The module's names, the lazy ones included (PEP 562)."""
    return sorted({*globals(), *__all__})
