"""PRISM language export of a POMDP (Storm's ``stormpy.parse_prism_program`` reads it).

The same product as the DRN export (:mod:`compiler.formats.drn`), written as a program that
Storm's own PRISM front end builds: one module with

* ``s : [0..|S|-1]``, the model state (hidden: not in ``observables``);
* ``o : [0..|O|+1]``, the last observation, the only observable: ``o < |O|`` is model
  observation ``o``, ``o = |O|`` means "nothing observed yet" and ``o = |O| + 1`` marks the
  initial state;
* ``started : bool``: the command ``[start] !started`` draws ``s`` from ``b0`` (the DRN's
  ``init`` state), then ``[a] started & s=i -> p : (s'=j) & (o'=z) + ...`` for each
  action and state, with ``p = T[a][i, j] O[a][j, z]``.

Every started state offers every action, so states that share an observation offer the same
action labels. The reward structure ``"cost"`` holds ``-R(s, a)`` per action and state
(Storm minimises costs). Model labels become ``label "name" = s=i | ...;``.

Names: PRISM identifiers ``[A-Za-z_][A-Za-z0-9_]*`` (no ``-``), not keywords; action labels
and labels are mangled by :data:`PRISM_NAMES`, with ``init``, ``deadlock`` (Storm's own
labels), ``start`` and the variable names reserved. Numbers are ``repr`` of floats (Storm's
PRISM parser takes exponents).

Examples
--------
>>> from compiler.ir.examples import valve
>>> m = valve()
>>> text = to_prism(m)
>>> text.splitlines()[1:3]
['//   s=0: ok', '//   s=1: leaking']
>>> print(text.splitlines()[17])
  [repair] started & s=0 -> 0.8 : (s'=0) & (o'=0) + 0.2 : (s'=0) & (o'=1);
"""

from __future__ import annotations

import os

import numpy as np

from compiler.atomic import atomic_text
from compiler.formats.drn import product_layout, successors
from compiler.formats.lexical import NameRule, positional
from compiler.formats.preflight import normalised
from compiler.ir.model import Model

START_ACTION = "start"
REWARD_MODEL = "cost"

PRISM_KEYWORDS = frozenset(
    """A bool clock const ctmc C double dtmc E endinit endinvariant endmodule endobservables
    endrewards endsystem false formula filter func F global G init invariant I int label
    max mdp min module X nondeterministic observable observables of Pmax Pmin P pomdp popta
    probabilistic prob pta rate rewards Rmax Rmin R S stochastic system true U W""".split()
)
PRISM_NAMES = NameRule(
    invalid=r"[^A-Za-z0-9_]+",
    prefix="l",
    strip="",
    reserved=PRISM_KEYWORDS | {START_ACTION, "deadlock", "s", "o", "started"},
)


def to_prism(model: Model) -> str:
    """The PRISM program of ``model`` (see the module docstring).

    Parameters
    ----------
    model : Model
        A well-formed model (checked first).

    Returns
    -------
    str

    Raises
    ------
    compiler.errors.ValidationError
        If a row of T or O is not a distribution.

    Examples
    --------
    >>> from compiler.ir.examples import valve
    >>> [line for line in to_prism(valve()).splitlines() if "[repair] started & s=1 ->" in line]
    ["  [repair] started & s=1 -> 0.8 : (s'=0) & (o'=0) + 0.2 : (s'=0) & (o'=1);"]
    """
    model = normalised(model, "prism")
    n_s, n_o = model.num_states, model.num_observations
    actions = PRISM_NAMES.unique(model.actions.names())
    legend = [f"//   s={i}: {name}" for i, name in enumerate(model.states.names())]
    legend += [f"//   o={z}: {name}" for z, name in enumerate(model.observations.names())]
    out = [
        f"// {model.name}: exported by pomdpc (observations folded into the state)",
        *legend,
        f"//   o={n_o}: nothing observed yet, o={n_o + 1}: before the start",
        "pomdp",
        "",
        "observables o endobservables",
        "",
        "module pomdp_model",
        "  started : bool init false;",
        f"  s : [0..{max(n_s - 1, 0)}] init 0;",
        f"  o : [0..{n_o + 1}] init {n_o + 1};",
    ]
    support = np.flatnonzero(model.b0 > 0).tolist()
    draws = " + ".join(
        f"{positional(model.b0[s])} : (started'=true) & (s'={s}) & (o'={n_o})" for s in support
    )
    out.append(f"  [{START_ACTION}] !started -> {draws};")
    rewards = []
    layout = product_layout(model)
    pairs = [
        f"(s'={t}) & (o'={z})"
        for t, z in zip(layout.pair_states.tolist(), layout.pair_observations.tolist(), strict=True)
    ]
    for a, name in enumerate(actions):
        updates = successors(model, layout, a)  # columns: the (s', o) pairs of the layout
        ptr = updates.indptr.tolist()
        branch = [
            f"{p!r} : {pairs[c]}"
            for c, p in zip(updates.indices.tolist(), updates.data.tolist(), strict=True)
        ]
        for s in range(n_s):
            out.append(f"  [{name}] started & s={s} -> {' + '.join(branch[ptr[s] : ptr[s + 1]])};")
            if model.R[s, a] != 0:
                rewards.append(f"  [{name}] started & s={s} : {positional(-model.R[s, a])};")
    out += ["endmodule", "", f'rewards "{REWARD_MODEL}"', *rewards, "endrewards", ""]
    for label, mangled in zip(model.labels, PRISM_NAMES.unique(model.labels), strict=True):
        states = np.flatnonzero(model.labels[label]).tolist()
        condition = " | ".join(f"s={s}" for s in states) if states else "false"
        out.append(f'label "{mangled}" = started & ({condition});')
    return "\n".join(out) + "\n"


def write(model: Model, path: str | os.PathLike[str]) -> None:
    """Write ``model`` as a PRISM POMDP program at ``path``, atomically.

    Parameters
    ----------
    model : Model
    path : path-like
        Usually ``OUT/NAME.prism``.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from compiler.ir.space import FactoredSpace
    >>> S = FactoredSpace.flat(["l", "r"]); A = FactoredSpace.flat(["listen"], "act")
    >>> m = Model(S, A, FactoredSpace.flat(["z"], "obs"), [np.eye(2)], [np.ones((2, 1))],
    ...           [[0.0], [0.0]], [0.5, 0.5], 0.9, name="t")
    >>> out = pathlib.Path(tempfile.mkdtemp()) / "t.prism"
    >>> write(m, out); out.read_text().count("[listen]")
    2
    """
    text = to_prism(model)
    with atomic_text(path) as handle:
        handle.write(text)
