"""The lower-tier matrix functions (seed 002, IV.F) by name: what each ``Op.function`` does.

Every function edits the matrix of one table (``T``, ``O`` or ``R``) of one action, restricted
to the rows an op's ``rows`` pattern selects (and the columns its ``cols`` pattern selects),
and returns the flat keys it wrote (for provenance and tracing). The engine
(:mod:`compiler.lower.engine`) calls them once per action the op's ``actions`` pattern selects;
users name them in scenario YAML (``function: set``) or build :class:`compiler.lower.op.Op`
objects. What an op of each function may say (tables, parameter names) is
:data:`compiler.lower.op.SIGNATURES`; what each does is in :mod:`compiler.lower.entries`
(entry arithmetic), :mod:`compiler.lower.rows` (whole rows) and :mod:`compiler.lower.mass`
(redistributing each row's mass).

Examples
--------
>>> sorted(FUNCTIONS)[:4]
['add', 'effect', 'frame', 'gaussian']
>>> FUNCTIONS["set"].signature.tables
'TOR'
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from compiler.lower.call import OpCall
from compiler.lower.entries import op_add, op_multiply, op_normalize, op_scale, op_set
from compiler.lower.mass import op_effect, op_gaussian, op_interpolate
from compiler.lower.op import SIGNATURES, Signature
from compiler.lower.rows import op_frame, op_product, op_similarity

#: A lower-tier function: edits ``call.store`` and returns the flat keys it wrote.
Function = Callable[[OpCall], np.ndarray]


@dataclass(frozen=True)
class LowerFunction:
    """A registered lower-tier function: its implementation and what an op of it may say.

    Parameters
    ----------
    apply : callable
        ``apply(call) -> written keys``.
    signature : Signature
        Its tables and parameter names (:data:`compiler.lower.op.SIGNATURES`).
    """

    apply: Function
    signature: Signature


_IMPLEMENTATIONS: dict[str, Function] = {
    "set": op_set,
    "add": op_add,
    "scale": op_scale,
    "multiply": op_multiply,
    "normalize": op_normalize,
    "frame": op_frame,
    "product": op_product,
    "similarity": op_similarity,
    "effect": op_effect,
    "gaussian": op_gaussian,
    "interpolate": op_interpolate,
}

#: Every lower-tier function by name (the names and order of :data:`SIGNATURES`).
FUNCTIONS: dict[str, LowerFunction] = {
    name: LowerFunction(_IMPLEMENTATIONS[name], signature) for name, signature in SIGNATURES.items()
}
