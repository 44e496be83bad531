"""PDDL and PPDDL abstractions of a POMDP, for classical and probabilistic planners.

Classical PDDL has neither noise nor partial observability, so what is written is an
*abstraction* of the underlying MDP (observations are dropped):

* **Atoms**: one nullary predicate per (state variable, value), e.g. ``(power-on)``,
  ``(valve-leaking)``; exactly one per variable holds. PDDL is case-insensitive, so names
  are folded to lower case and made unique afterwards (:data:`lexical.PDDL_NAMES`).
* **Operators** are ground, one per (action, state) with the state's atoms as precondition
  and the changed variables as effect (delete the old value, add the new). The
  **determinisation** (``determinisation=``) is either

  - ``"all-outcomes"`` (default, as in FF-Replan): one operator per possible successor,
    ``ACTION--sS--oK`` for the K-th most likely successor of state S; every state reachable
    in the POMDP stays reachable in the abstraction, or
  - ``"most-likely"``: only the most likely successor, ``ACTION--sS`` (ties go to the lower
    state index).

  Outcomes that leave the state unchanged are dropped (they cannot help reach a goal).
* **Costs** (``:action-costs``): ``c(s, a) = max R - R(s, a) >= 0``, i.e. the negated reward
  shifted so the best action in the best state is free; ``(:metric minimize (total-cost))``.
* **Initial state**: the most likely state of ``b0`` (ties to the lower index).
* **Goal**: the states of a label (``goal=`` names it; by default the label ``goal`` if the
  model has one, else its only label). Otherwise (no labels, or several and none called
  ``goal``, which also warns) the goal is the states with maximal reward ``max_a R(s, a)``.
  A goal that is one conjunction of atoms is written as such; any other goal (a
  disjunction) is compiled away, since the ``pddl`` package refuses disjunctive problem
  goals: zero-cost operators ``reach-goal--K``, one per case of the disjunction, add the
  atom ``(reached-goal)``, which is then the goal.

The **PPDDL** version has one operator per (action, state) whose effect is
``(probabilistic p1 e1 p2 e2 ...)`` over the successors that change the state; the
self-loop's mass is PPDDL's implicit "no change". Costs use ``:action-costs`` as well
(``pypddl`` refuses ``:rewards``), and the probabilities are nudged down in the last bit
where needed so that their sum never exceeds 1 (``pypddl`` refuses a sum above 1).

Examples
--------
>>> import numpy as np
>>> from compiler.model import Model
>>> from compiler.space import FactoredSpace
>>> S = FactoredSpace.flat(["ok", "leaking"]); A = FactoredSpace.flat(["wait", "repair"], "act")
>>> Z = FactoredSpace.flat(["dry", "wet"], "sensor")
>>> m = Model(S, A, Z, [[[0.9, 0.1], [0, 1]], [[1, 0], [1, 0]]], [[[0.8, 0.2], [0.3, 0.7]]] * 2,
...           [[0, -5], [-10, -5]], b0=[0.8, 0.2], discount=0.95, name="valve")
>>> texts = build(m)
>>> [line.strip() for line in texts.domain.splitlines() if "(:action" in line]
['(:action wait--s0--o1', '(:action repair--s1--o1']
>>> texts.problem.splitlines()[-3].strip()
'(:goal (state-ok))'
"""

from __future__ import annotations

import itertools
import os
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np

from ..atomic import atomic_text
from ..errors import PomdpcWarning, ValidationError, did_you_mean
from ..model import Model
from .lexical import PDDL_NAMES, positional
from .preflight import normalised

Determinisation = Literal["all-outcomes", "most-likely"]
DOMAIN_SUFFIX = "_domain.pddl"


@dataclass(frozen=True)
class PddlTexts:
    """The four files of a PDDL export.

    Attributes
    ----------
    domain, problem : str
        The deterministic abstraction (``NAME_domain.pddl``, ``NAME_problem.pddl``).
    ppddl_domain, ppddl_problem : str
        The probabilistic version (``NAME_domain.ppddl``, ``NAME_problem.ppddl``).
    atoms : list of list of str
        ``atoms[i][v]``: the predicate of state variable ``i`` having value ``v``.
    goal_states : numpy.ndarray
        Flat indices of the goal states.
    """

    domain: str
    problem: str
    ppddl_domain: str
    ppddl_problem: str
    atoms: list[list[str]]
    goal_states: np.ndarray


def goal_mask(model: Model, goal: str | None = None) -> np.ndarray:
    """The goal states as a boolean mask (see the module docstring for the default).

    Parameters
    ----------
    model : Model
    goal : str, optional
        A label of the model.

    Returns
    -------
    numpy.ndarray of bool

    Raises
    ------
    ValidationError
        If ``goal`` is not a label, or the chosen label holds in no state.

    Examples
    --------
    >>> from compiler.space import FactoredSpace
    >>> S = FactoredSpace.flat(["a", "b"]); A = FactoredSpace.flat(["x"], "act")
    >>> m = Model(S, A, FactoredSpace.flat(["z"], "o"), [np.eye(2)], [np.ones((2, 1))],
    ...           [[0.0], [1.0]], [1.0, 0.0], 0.9)
    >>> goal_mask(m).tolist()
    [False, True]
    """
    if goal is None:
        if "goal" in model.labels:
            goal = "goal"
        elif len(model.labels) == 1:
            goal = next(iter(model.labels))
        elif model.labels:
            warnings.warn(
                PomdpcWarning(
                    f"the model has {len(model.labels)} labels and none is called 'goal'; "
                    "the PDDL goal is the states with maximal reward",
                    hint="pass goal=<label>, one of " + ", ".join(sorted(model.labels)),
                ),
                stacklevel=2,
            )
    if goal is None:
        best = model.R.max(axis=1)
        return best >= best.max()
    if goal not in model.labels:
        raise ValidationError(
            f"the model has no label '{goal}' to use as the PDDL goal",
            hint=did_you_mean(goal, model.labels),
        )
    mask = model.labels[goal]
    if not mask.any():
        raise ValidationError(f"the goal label '{goal}' holds in no state")
    return mask


def _atoms(model: Model) -> list[list[str]]:
    taken: set[str] = set()
    return [
        PDDL_NAMES.unique([f"{v.name}-{value}" for value in v.values], taken)
        for v in model.states.variables
    ]


class _StateText:
    """Atoms, preconditions and effects of flat states (digits decoded once)."""

    def __init__(self, model: Model, atoms: list[list[str]]):
        self.atoms = atoms
        self.all_digits = model.states.decode(np.arange(model.num_states)).tolist()
        self._conjunctions: dict[int, str] = {}

    def digits(self, states: np.ndarray) -> np.ndarray:
        return np.array([self.all_digits[s] for s in np.asarray(states).tolist()])

    def conjunction(self, s: int) -> str:
        if s not in self._conjunctions:
            parts = [f"({self.atoms[i][d]})" for i, d in enumerate(self.all_digits[s])]
            self._conjunctions[s] = parts[0] if len(parts) == 1 else f"(and {' '.join(parts)})"
        return self._conjunctions[s]

    def change(self, s: int, t: int) -> list[str]:
        """The literals that turn state ``s`` into state ``t``."""
        parts = []
        for i, (d_old, d_new) in enumerate(
            zip(self.all_digits[s], self.all_digits[t], strict=True)
        ):
            if d_old != d_new:
                parts += [f"(not ({self.atoms[i][d_old]}))", f"({self.atoms[i][d_new]})"]
        return parts


def _goal_cases(states: _StateText, mask: np.ndarray) -> list[list[str]]:
    """The goal as a disjunction of conjunctions of atoms (one case per list).

    A goal that is a product of per-variable value sets gives one case per combination of
    the constrained variables' values (a single case if each has one value); any other goal
    gives one case per goal state.
    """
    chosen = np.flatnonzero(mask)
    digits = states.digits(chosen)
    value_sets = [np.unique(digits[:, i]).tolist() for i in range(digits.shape[1])]
    if int(np.prod([len(v) for v in value_sets])) != len(chosen):
        return [[states.atoms[i][d] for i, d in enumerate(states.all_digits[s])] for s in chosen]
    constrained = [i for i, v in enumerate(value_sets) if len(v) < len(states.atoms[i])]
    combos = itertools.product(*(value_sets[i] for i in constrained))
    return [
        [states.atoms[i][d] for i, d in zip(constrained, combo, strict=True)] for combo in combos
    ]


def _conjunction(atoms: list[str]) -> str:
    parts = [f"({a})" for a in atoms]
    return parts[0] if len(parts) == 1 else f"(and {' '.join(parts)})"


def _costs(model: Model) -> np.ndarray:
    return model.R.max() - model.R


def _ranked(successors: np.ndarray, probs: np.ndarray, s: int) -> tuple[list[int], list[float]]:
    """Successors of one (a, s) row, most likely first (ties: lower index), and the first one.

    Returns the ranked successors other than ``s`` with their probabilities.
    """
    order = np.lexsort((successors, -probs))
    kept = [(int(successors[k]), float(probs[k])) for k in order.tolist() if successors[k] != s]
    return [t for t, _ in kept], [p for _, p in kept]


def _most_likely(successors: np.ndarray, probs: np.ndarray) -> int:
    return int(successors[np.lexsort((successors, -probs))[0]])


def _subunit(probs: list[float]) -> list[float]:
    """Probabilities whose floating-point sum (in order, and exactly) is at most 1."""
    values = list(probs)
    while sum(values) > 1.0 or float(np.sum(values)) > 1.0:
        k = int(np.argmax(values))
        values[k] = float(np.nextafter(values[k], 0.0))
    return values


def _cost_effect(cost: float) -> str:
    return f"(increase (total-cost) {positional(cost)})"


def _operator(name: str, precondition: str, effects: list[str]) -> str:
    return (
        f"  (:action {name}\n    :parameters ()\n    :precondition {precondition}\n"
        f"    :effect (and {' '.join(effects)}))\n"
    )


def _domain(name: str, requirements: list[str], atoms: list[list[str]], operators: list[str]):
    predicates = " ".join(f"({a})" for row in atoms for a in row)
    return (
        f"(define (domain {name})\n"
        f"  (:requirements {' '.join(requirements)})\n"
        f"  (:predicates {predicates})\n"
        "  (:functions (total-cost) - number)\n" + "".join(operators) + ")\n"
    )


def _problem(domain: str, init: str, goal: str) -> str:
    return (
        f"(define (problem {domain}-problem)\n  (:domain {domain})\n"
        f"  (:init {init} (= (total-cost) 0))\n  (:goal {goal})\n"
        "  (:metric minimize (total-cost))\n)\n"
    )


def build(
    model: Model,
    *,
    determinisation: Determinisation = "all-outcomes",
    goal: str | None = None,
) -> PddlTexts:
    """Translate ``model`` into PDDL and PPDDL domain and problem texts.

    Parameters
    ----------
    model : Model
        A well-formed model (checked first).
    determinisation : {"all-outcomes", "most-likely"}
        How the classical domain determinises T (see the module docstring).
    goal : str, optional
        The label whose states are the goal.

    Returns
    -------
    PddlTexts

    Raises
    ------
    compiler.errors.ValidationError
        If the model is malformed, the goal label is unknown or empty, or
        ``determinisation`` is unknown.
    """
    model = normalised(model, "pddl")
    if determinisation not in ("all-outcomes", "most-likely"):
        raise ValidationError(
            f"unknown determinisation '{determinisation}'",
            hint=did_you_mean(determinisation, ["all-outcomes", "most-likely"]),
        )
    atoms = _atoms(model)
    states = _StateText(model, atoms)
    actions = PDDL_NAMES.unique(model.actions.names(), set(PDDL_NAMES.reserved))
    costs = _costs(model)
    mask = goal_mask(model, goal)
    cases = _goal_cases(states, mask)
    goal_operators = []
    if len(cases) == 1:
        goal_text = _conjunction(cases[0])
    else:  # a disjunctive goal, compiled into free operators that add one goal atom
        reached = PDDL_NAMES.unique(["reached-goal"], {a for row in atoms for a in row})[0]
        goal_text = f"({reached})"
        effect = [f"({reached})", _cost_effect(0.0)]
        goal_operators = [
            _operator(f"reach-goal--{k}", _conjunction(case), effect)
            for k, case in enumerate(cases, start=1)
        ]

    classical, probabilistic = [], []
    for a, action in enumerate(actions):
        t = model.T[a]
        ptr = t.indptr.tolist()
        for s in range(model.num_states):
            row_cols, row_probs = t.indices[ptr[s] : ptr[s + 1]], t.data[ptr[s] : ptr[s + 1]]
            successors, probs = _ranked(row_cols, row_probs, s)
            if not successors:
                continue  # the action never changes this state
            pre = states.conjunction(s)
            cost = _cost_effect(costs[s, a])
            if determinisation == "most-likely":
                best = _most_likely(row_cols, row_probs)
                if best != s:
                    classical.append(
                        _operator(f"{action}--s{s}", pre, [*states.change(s, best), cost])
                    )
            else:
                for k, succ in enumerate(successors, start=1):
                    classical.append(
                        _operator(f"{action}--s{s}--o{k}", pre, [*states.change(s, succ), cost])
                    )
            branches = " ".join(
                f"{positional(p)} (and {' '.join(states.change(s, succ))})"
                for succ, p in zip(successors, _subunit(probs), strict=True)
            )
            probabilistic.append(
                _operator(f"{action}--s{s}", pre, [f"(probabilistic {branches})", cost])
            )

    name = PDDL_NAMES.legal(model.name)
    requirements = [":strips", ":action-costs"]
    predicates = atoms + ([[reached]] if goal_operators else [])
    classical += goal_operators
    probabilistic += goal_operators
    init = states.conjunction(int(np.argmax(model.b0)))
    init_atoms = init[5:-1] if init.startswith("(and ") else init
    return PddlTexts(
        domain=_domain(name, requirements, predicates, classical),
        problem=_problem(name, init_atoms, goal_text),
        ppddl_domain=_domain(
            name, [*requirements, ":probabilistic-effects"], predicates, probabilistic
        ),
        ppddl_problem=_problem(name, init_atoms, goal_text),
        atoms=atoms,
        goal_states=np.flatnonzero(mask),
    )


def companion_paths(domain_path: str | os.PathLike[str]) -> dict[str, Path]:
    """The four output paths for ``OUT/NAME_domain.pddl``.

    Examples
    --------
    >>> sorted(p.name for p in companion_paths("out/valve_domain.pddl").values())
    ['valve_domain.pddl', 'valve_domain.ppddl', 'valve_problem.pddl', 'valve_problem.ppddl']
    """
    path = Path(domain_path)
    stem = path.name[: -len(DOMAIN_SUFFIX)] if path.name.endswith(DOMAIN_SUFFIX) else path.stem
    return {
        "domain": path,
        "problem": path.with_name(f"{stem}_problem.pddl"),
        "ppddl_domain": path.with_name(f"{stem}_domain.ppddl"),
        "ppddl_problem": path.with_name(f"{stem}_problem.ppddl"),
    }


def write(
    model: Model,
    path: str | os.PathLike[str],
    *,
    determinisation: Determinisation = "all-outcomes",
    goal: str | None = None,
) -> PddlTexts:
    """Write the PDDL domain at ``path`` and the problem and PPDDL files beside it, atomically.

    Parameters
    ----------
    model : Model
    path : path-like
        ``OUT/NAME_domain.pddl``; see :func:`companion_paths` for the other three.
    determinisation : {"all-outcomes", "most-likely"}
    goal : str, optional
        The label whose states are the goal.

    Returns
    -------
    PddlTexts
    """
    texts = build(model, determinisation=determinisation, goal=goal)
    for key, target in companion_paths(path).items():
        with atomic_text(target) as handle:
            handle.write(getattr(texts, key))
    return texts
