"""PDDL and PPDDL abstractions of a POMDP, for classical and probabilistic planners.

Classical PDDL has neither noise nor partial observability, so what is written is an
*abstraction* of the underlying MDP (observations are dropped):

* **Atoms**: one typed predicate per state variable, ``(power ?v - power-value)``, whose
  objects are the variable's values (``(power on)``, ``(valve leaking)``); exactly one per
  variable holds. PDDL is case-insensitive, so every name is folded to lower case and made
  unique afterwards, across predicates, types, objects and actions
  (:data:`lexical.PDDL_NAMES`).
* **Operators** are lifted, one per model action, over the current values ``?x1 ..`` and
  the next values ``?y1 ..``: precondition ``(and (power ?x1) (valve ?x2) (succ-act ?x1 ?x2
  ?y1 ?y2))``, effect: delete the old values, add the new ones. The transitions live in the
  problem as static facts ``(succ-act ..)``, so the files stay O(nnz T) and planners ground
  exactly the transitions that exist. The **determinisation** (``determinisation=``) picks
  those facts:

  - ``"all-outcomes"`` (default, as in FF-Replan): every possible successor, so every state
    reachable in the POMDP stays reachable in the abstraction, or
  - ``"most-likely"``: only the most likely successor (ties go to the lower state index).

  Outcomes that leave the state unchanged are dropped (they cannot help reach a goal).
* **Costs** (``:action-costs``): ``c(s, a) = max R - R(s, a) >= 0``, i.e. the negated reward
  shifted so the best action in the best state is free, as static functions
  ``(= (cost-act on ok) 5.0)`` and ``(increase (total-cost) (cost-act ?x1 ?x2))``;
  ``(:metric minimize (total-cost))``.
* **Initial state**: the most likely state of ``b0`` (ties to the lower index).
* **Goal**: the states of a label (``goal=`` names it; by default the label ``goal`` if the
  model has one, else its only label). Otherwise (no labels, or several and none called
  ``goal``, which also warns) the goal is the states with maximal reward ``max_a R(s, a)``.
  A goal that is one conjunction of atoms (a product of single values) is written as such;
  any other goal is a disjunction, which the ``pddl`` package refuses in a problem, so it is
  compiled away: static facts ``(goal-state ..)`` name the goal states and a zero-cost
  operator ``reach-goal`` adds ``(reached-goal)``, which is then the goal.

The **PPDDL** version is ground (pypddl cannot take probabilities from facts): one operator
``ACTION--sS`` per (action, state) whose effect is
``(probabilistic p1 e1 p2 e2 ...)`` over the successors that change the state; the
self-loop's mass is PPDDL's implicit "no change". Costs use ``:action-costs`` as well
(``pypddl`` refuses ``:rewards``), and the probabilities are nudged down in the last bit
where needed so that their sum never exceeds 1 (``pypddl`` refuses a sum above 1).

Why this module is long: the PDDL and PPDDL writers share the naming, the determinisation,
the costs and the goal, which are most of the module; a third of it is this description.

Examples
--------
>>> from compiler.ir.examples import valve
>>> m = valve()
>>> texts = build(m)
>>> [line.strip() for line in texts.domain.splitlines() if "(:action" in line]
['(:action wait', '(:action repair']
>>> [line.strip() for line in texts.problem.splitlines() if "succ-" in line or "goal" in line]
['(succ-wait ok leaking)', '(succ-repair leaking ok)', '(:goal (state ok))']
"""

from __future__ import annotations

import os
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np

from compiler.atomic import atomic_text
from compiler.errors import PomdpcWarning, ValidationError, did_you_mean
from compiler.formats.lexical import PDDL_NAMES, positional
from compiler.formats.preflight import normalised
from compiler.ir.model import Model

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
    >>> from compiler.ir.space import FactoredSpace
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
                    hint="call one label 'goal' (or pass goal=LABEL to "
                    "compiler.formats.pddl.write); labels: " + ", ".join(sorted(model.labels)),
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


class _Vocabulary:
    """Every PDDL name of one export, in one case-insensitive namespace."""

    def __init__(self, model: Model):
        taken = set(PDDL_NAMES.reserved)
        variables = model.states.variables
        self.predicates = PDDL_NAMES.unique([v.name for v in variables], taken)
        self.types = PDDL_NAMES.unique([f"{p}-value" for p in self.predicates], taken)
        self.actions = PDDL_NAMES.unique(model.actions.names(), taken)
        self.successor = PDDL_NAMES.unique([f"succ-{a}" for a in self.actions], taken)
        self.cost = PDDL_NAMES.unique([f"cost-{a}" for a in self.actions], taken)
        self.goal_state, self.reached, self.reach = PDDL_NAMES.unique(
            ["goal-state", "reached-goal", "reach-goal"], taken
        )
        self.objects: list[list[str]] = []
        for v, pred in zip(variables, self.predicates, strict=True):
            legal = [PDDL_NAMES.legal(value) for value in v.values]
            prefixed = [f"{pred}-{x}" if x in taken else x for x in legal]
            self.objects.append(PDDL_NAMES.unique(prefixed, taken))
        #: atoms[i][v]: "predicate object" of variable i having value v
        self.atoms = [
            [f"{pred} {obj}" for obj in objs]
            for pred, objs in zip(self.predicates, self.objects, strict=True)
        ]

    def parameters(self, prefix: str) -> str:
        return " ".join(f"?{prefix}{i + 1} - {t}" for i, t in enumerate(self.types))

    def arguments(self, prefix: str) -> str:
        return " ".join(f"?{prefix}{i + 1}" for i in range(len(self.types)))


class _StateText:
    """Atoms, preconditions and effects of flat states (digits decoded once)."""

    def __init__(self, model: Model, words: _Vocabulary):
        self.words = words
        self.all_digits = model.states.decode(np.arange(model.num_states)).tolist()
        self._conjunctions: dict[int, str] = {}

    def objects(self, s: int) -> str:
        """The value objects of state ``s``, space-separated (arguments of a fact)."""
        return " ".join(self.words.objects[i][d] for i, d in enumerate(self.all_digits[s]))

    def conjunction(self, s: int) -> str:
        if s not in self._conjunctions:
            parts = [f"({self.words.atoms[i][d]})" for i, d in enumerate(self.all_digits[s])]
            self._conjunctions[s] = parts[0] if len(parts) == 1 else f"(and {' '.join(parts)})"
        return self._conjunctions[s]

    def change(self, s: int, t: int) -> list[str]:
        """The literals that turn state ``s`` into state ``t``."""
        atoms, parts = self.words.atoms, []
        for i, (old, new) in enumerate(zip(self.all_digits[s], self.all_digits[t], strict=True)):
            if old != new:
                parts += [f"(not ({atoms[i][old]}))", f"({atoms[i][new]})"]
        return parts


def _single_goal(states: _StateText, mask: np.ndarray) -> str | None:
    """The goal as one conjunction if it is a product of single values (or everything)."""
    chosen = np.flatnonzero(mask)
    digits = np.array([states.all_digits[s] for s in chosen.tolist()])
    value_sets = [np.unique(digits[:, i]).tolist() for i in range(digits.shape[1])]
    sizes = [len(objs) for objs in states.words.objects]
    if any(1 < len(v) < k for v, k in zip(value_sets, sizes, strict=True)):
        return None
    if int(np.prod([len(v) for v in value_sets])) != len(chosen):
        return None
    parts = [
        f"({states.words.atoms[i][v[0]]})"
        for i, (v, k) in enumerate(zip(value_sets, sizes, strict=True))
        if len(v) == 1 < k
    ]
    if not parts:
        return "(and)"
    return parts[0] if len(parts) == 1 else f"(and {' '.join(parts)})"


def _costs(model: Model) -> np.ndarray:
    return model.R.max() - model.R


def _ranked(
    successors: np.ndarray, probs: np.ndarray, s: int
) -> tuple[int, list[int], list[float]]:
    """One (a, s) row: its most likely successor (ties: lower index), and the successors
    other than ``s``, most likely first, with their probabilities."""
    order = np.lexsort((successors, -probs)).tolist()
    kept = [(int(successors[k]), float(probs[k])) for k in order if successors[k] != s]
    return int(successors[order[0]]), [t for t, _ in kept], [p for _, p in kept]


def _subunit(probs: list[float]) -> list[float]:
    """Probabilities whose floating-point sum (in order, and exactly) is at most 1."""
    values = list(probs)
    while sum(values) > 1.0 or float(np.sum(values)) > 1.0:
        k = int(np.argmax(values))
        values[k] = float(np.nextafter(values[k], 0.0))
    return values


def _operator(name: str, parameters: str, precondition: str, effects: list[str]) -> str:
    return (
        f"  (:action {name}\n    :parameters ({parameters})\n    :precondition {precondition}\n"
        f"    :effect (and {' '.join(effects)}))\n"
    )


def _lifted_operators(words: _Vocabulary, with_goal: bool) -> list[str]:
    now, nxt = words.arguments("x"), words.arguments("y")
    holds = " ".join(f"({p} ?x{i + 1})" for i, p in enumerate(words.predicates))
    moves = []
    for i, p in enumerate(words.predicates):
        moves += [f"(not ({p} ?x{i + 1}))", f"({p} ?y{i + 1})"]
    parameters = f"{words.parameters('x')} {words.parameters('y')}"
    operators = [
        _operator(
            action,
            parameters,
            f"(and {holds} ({succ} {now} {nxt}))",
            [*moves, f"(increase (total-cost) ({cost} {now}))"],
        )
        for action, succ, cost in zip(words.actions, words.successor, words.cost, strict=True)
    ]
    if with_goal:
        operators.append(_reach_goal(words))
    return operators


def _reach_goal(words: _Vocabulary) -> str:
    holds = " ".join(f"({p} ?x{i + 1})" for i, p in enumerate(words.predicates))
    return _operator(
        words.reach,
        words.parameters("x"),
        f"(and {holds} ({words.goal_state} {words.arguments('x')}))",
        [f"({words.reached})"],
    )


def _typed_objects(words: _Vocabulary) -> str:
    return " ".join(
        f"{' '.join(objs)} - {t}" for objs, t in zip(words.objects, words.types, strict=True)
    )


def _domain(
    name: str,
    requirements: list[str],
    words: _Vocabulary,
    lifted: bool,
    goal: bool,
    operators: list[str],
) -> str:
    """A domain; a ground one (not ``lifted``) names the values, so declares them constants."""
    predicates = [f"({p} ?x - {t})" for p, t in zip(words.predicates, words.types, strict=True)]
    functions = ["(total-cost) - number"]
    now, nxt = words.parameters("x"), words.parameters("y")
    if lifted:
        predicates += [f"({succ} {now} {nxt})" for succ in words.successor]
        functions += [f"({cost} {now}) - number" for cost in words.cost]
    if goal:
        predicates += [f"({words.goal_state} {now})", f"({words.reached})"]
    constants = "" if lifted else f"  (:constants {_typed_objects(words)})\n"
    listed = "\n".join(f"    {p}" for p in predicates)
    return (
        f"(define (domain {name})\n"
        f"  (:requirements {' '.join(requirements)})\n"
        f"  (:types {' '.join(words.types)})\n{constants}"
        f"  (:predicates\n{listed})\n"
        f"  (:functions {' '.join(functions)})\n" + "".join(operators) + ")\n"
    )


def _problem(name: str, words: _Vocabulary, init: list[str], goal: str, objects: bool) -> str:
    declared = f"  (:objects {_typed_objects(words)})\n" if objects else ""
    facts = "".join(f"    {fact}\n" for fact in init)
    return (
        f"(define (problem {name}-problem)\n  (:domain {name})\n{declared}"
        f"  (:init\n{facts}    (= (total-cost) 0))\n  (:goal {goal})\n"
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

    Examples
    --------
    >>> from compiler.ir.examples import valve
    >>> texts = build(valve(), determinisation="most-likely")
    >>> [line.strip() for line in texts.problem.splitlines() if "succ-" in line]
    ['(succ-repair leaking ok)']
    """
    model = normalised(model, "pddl")
    if determinisation not in ("all-outcomes", "most-likely"):
        raise ValidationError(
            f"unknown determinisation '{determinisation}'",
            hint=did_you_mean(determinisation, ["all-outcomes", "most-likely"]),
        )
    words = _Vocabulary(model)
    states = _StateText(model, words)
    costs = _costs(model)
    mask = goal_mask(model, goal)
    single = _single_goal(states, mask)
    goal_text = single if single is not None else f"({words.reached})"
    goal_facts = (
        []
        if single is not None
        else [f"({words.goal_state} {states.objects(s)})" for s in np.flatnonzero(mask).tolist()]
    )

    transition_facts, cost_facts, probabilistic = [], [], []
    for a, action in enumerate(words.actions):
        t = model.T[a]
        ptr = t.indptr.tolist()
        for s in range(model.num_states):
            best, successors, probs = _ranked(
                t.indices[ptr[s] : ptr[s + 1]], t.data[ptr[s] : ptr[s + 1]], s
            )
            if not successors:
                continue  # the action never changes this state
            here = states.objects(s)
            cost = positional(costs[s, a])
            cost_facts.append(f"(= ({words.cost[a]} {here}) {cost})")
            if determinisation == "all-outcomes":
                kept = successors
            else:  # the most likely successor, unless that is staying put
                kept = [best] if best != s else []
            transition_facts += [f"({words.successor[a]} {here} {states.objects(u)})" for u in kept]
            branches = " ".join(
                f"{positional(p)} (and {' '.join(states.change(s, u))})"
                for u, p in zip(successors, _subunit(probs), strict=True)
            )
            probabilistic.append(
                _operator(
                    f"{action}--s{s}",
                    "",
                    states.conjunction(s),
                    [f"(probabilistic {branches})", f"(increase (total-cost) {cost})"],
                )
            )

    name = PDDL_NAMES.legal(model.name)
    requirements = [":strips", ":typing", ":action-costs"]
    start = np.argmax(model.b0)
    init = [f"({words.atoms[i][d]})" for i, d in enumerate(states.all_digits[int(start)])]
    has_goal_op = single is None
    ppddl_ops = probabilistic + ([_reach_goal(words)] if has_goal_op else [])
    return PddlTexts(
        domain=_domain(
            name,
            [*requirements, ":numeric-fluents"],  # the pddl package wants it for cost-* terms
            words,
            True,
            has_goal_op,
            _lifted_operators(words, has_goal_op),
        ),
        problem=_problem(
            name, words, init + goal_facts + transition_facts + cost_facts, goal_text, True
        ),
        ppddl_domain=_domain(
            name, [*requirements, ":probabilistic-effects"], words, False, has_goal_op, ppddl_ops
        ),
        ppddl_problem=_problem(name, words, init + goal_facts, goal_text, False),
        atoms=words.atoms,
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

    Examples
    --------
    >>> import tempfile
    >>> from compiler.ir.examples import valve
    >>> out = Path(tempfile.mkdtemp()) / "valve_domain.pddl"
    >>> write(valve(), out).goal_states.tolist()  # no labels: the states of maximal reward
    [0]
    >>> sorted(p.name for p in out.parent.iterdir())[:2]
    ['valve_domain.pddl', 'valve_domain.ppddl']
    """
    texts = build(model, determinisation=determinisation, goal=goal)
    for key, target in companion_paths(path).items():
        with atomic_text(target) as handle:
            handle.write(getattr(texts, key))
    return texts
