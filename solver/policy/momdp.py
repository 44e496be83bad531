"""SARSOP's split of a state into observed and hidden parts (mixed observability, MOMDP).

A state variable marked fully observed (``Variable.observed``, POMDPX ``fullyObs="true"``)
is seen exactly by the robot: the observation model reveals it. SARSOP writes a state as
``(x, y)``: ``x`` joins the observed variables and ``y`` the hidden ones, each in
declaration order with the last variable fastest. Our flat states enumerate every variable
in declaration order, so flat state ``s`` is the pair ``(x(s), y(s))`` of its digits. Policy
files (:mod:`solver.policy.sarsop_xml`) and the simulator (:mod:`solver.simulation`) use
this correspondence; :func:`policy_layout` says which layout, flat or split, the model file
a policy is for needs.

Examples
--------
>>> from compiler.ir.examples import tiger
>>> MomdpLayout.of(tiger()).is_flat
True
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np

from compiler.ir.model import Model


@dataclass(frozen=True)
class MomdpLayout:
    """Where each flat state sits in SARSOP's ``(x, y)`` split of a model.

    Attributes
    ----------
    x, y : numpy.ndarray of int, shape (|S|,)
        Joint observed and joint hidden index of every flat state.
    num_x, num_y : int
        ``numObsValue`` and ``vectorLength`` of the model's policies.
    """

    x: np.ndarray
    y: np.ndarray
    num_x: int
    num_y: int

    @classmethod
    def of(cls, model: Model) -> MomdpLayout:
        """The split of ``model``'s state space (``num_x = 1`` without observed variables).

        Examples
        --------
        >>> from compiler.ir.model import Model
        >>> from compiler.ir.space import FactoredSpace, Variable
        >>> import numpy as np
        >>> S = FactoredSpace([Variable("power", ("off", "on"), observed=True),
        ...                    Variable("valve", ("ok", "leaking"))])
        >>> m = Model(S, FactoredSpace.flat(["wait"], "action"),
        ...           FactoredSpace.flat(["z"], "observation"), [np.eye(4)],
        ...           [np.ones((4, 1))], np.zeros((4, 1)), np.full(4, 0.25), 0.95)
        >>> layout = MomdpLayout.of(m)
        >>> layout.x.tolist(), layout.y.tolist(), layout.num_x, layout.num_y
        ([0, 0, 1, 1], [0, 1, 0, 1], 2, 2)
        """
        space = model.states
        digits = space.decode(np.arange(space.size))
        observed = np.array([v.observed for v in space.variables], dtype=bool)

        def joint(mask: np.ndarray) -> tuple[np.ndarray, int]:
            sizes = space.sizes[mask]
            strides = np.ones(sizes.size, dtype=np.int64)
            for i in range(sizes.size - 2, -1, -1):
                strides[i] = strides[i + 1] * sizes[i + 1]
            return digits[:, mask] @ strides, int(np.prod(sizes))

        x, num_x = joint(observed)
        y, num_y = joint(~observed)
        return cls(x=x, y=y, num_x=num_x, num_y=num_y)

    @property
    def is_flat(self) -> bool:
        """True when nothing is fully observed (one ``x``)."""
        return self.num_x == 1


#: ``"flat"``: one vector entry per state (what SARSOP reads for a ``.pomdp``, and pomdp_py);
#: ``"momdp"``: SARSOP's split by the fully observed variables (what it reads for a POMDPX
#: declaring them ``fullyObs``); ``"auto"``: :func:`policy_layout` decides.
Layout = Literal["auto", "flat", "momdp"]


def policy_layout(
    model: Model, model_file: str | os.PathLike[str] | None = None
) -> Literal["flat", "momdp"]:
    """The layout SARSOP's tools (and pomdp_py) accept on the model file a policy is for.

    SARSOP reads a ``.pomdp`` as a flat POMDP, so its policies there have one entry per
    state; it reads a POMDPX with ``fullyObs`` variables as a MOMDP, whose policies are split
    by the observed part. The layout is therefore a property of the file, not of the model:
    a ``.pomdp`` export of a model with observed variables needs flat vectors.

    Parameters
    ----------
    model : Model
    model_file : path-like, optional
        The file the policy is for (``pomdpc solve`` passes its MODEL): MOMDP for a
        ``.pomdpx`` when the model has observed variables, flat for anything else (a
        ``.pomdp``; a ``.yaml`` or ``.npz`` no outside tool reads, whose ``.pomdp`` export and
        pomdp_py need flat vectors). Without it, the format the model was read from
        (``metadata["format"]``) decides the same way, and a model not read from a file
        (compiled, built in memory) gets the MOMDP layout when it has observed variables,
        as pomdpsol writes it for their POMDPX export.

    Returns
    -------
    {"flat", "momdp"}
        ``"momdp"`` only for a model with observed variables.

    Examples
    --------
    >>> from compiler.ir.space import FactoredSpace, Variable
    >>> S = FactoredSpace([Variable("door", ("open", "shut"), observed=True)])
    >>> Z = FactoredSpace.flat(["open", "shut"], "seen")
    >>> m = Model(S, FactoredSpace.flat(["go"], "action"), Z, [np.eye(2)], [np.eye(2)],
    ...           np.zeros((2, 1)), [1.0, 0.0], 0.9)
    >>> policy_layout(m, "door.pomdpx"), policy_layout(m, "door.pomdp"), policy_layout(m)
    ('momdp', 'flat', 'momdp')
    """
    if not model.observed_variables:
        return "flat"
    if model_file is not None:
        return "momdp" if Path(model_file).suffix.lower() == ".pomdpx" else "flat"
    return "flat" if model.metadata.get("format") == "pomdp" else "momdp"
