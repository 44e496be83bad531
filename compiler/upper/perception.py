"""Perception rules: one similarity metric per modality, combined into one observation op.

A perception block's template (function ``similarity``) gives a metric for each modality it
perceives (:mod:`compiler.upper.similarity`). For every action and location the metrics of all
perception rules that apply are combined into one ``similarity`` op (the product observation
model, seed 002 IV.C); when two rules model the same modality there, the later one wins (a
general rule refined by a specific one).

Examples
--------
>>> from compiler.ir.space import FactoredSpace
>>> from compiler.scenario.spaces import ScenarioSpaces
>>> S = FactoredSpace.flat(["a", "b"], "v")
>>> spaces = ScenarioSpaces(S, FactoredSpace.flat(["go"], "action"), S)
>>> combine_perception([], spaces)
[]
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from compiler.errors import ScenarioError
from compiler.ir.space import WILDCARD, PatternError
from compiler.lower.build import Op
from compiler.scenario.spaces import ScenarioSpaces
from compiler.upper.knowledge import instance_values
from compiler.upper.patterns import action_pattern
from compiler.upper.rules import Rule, block_error, rule_error
from compiler.upper.similarity import MetricError, metric_from_spec
from ontology import ResolvedInstance


@dataclass
class Perception:
    """One perception rule's metrics, before they are combined per action and location.

    Parameters
    ----------
    rule : Rule
    actions : numpy.ndarray
        The action indices the rule applies to.
    location : tuple of (str, str) or None
        ``(variable, value)`` of the rule's location argument, if any.
    metrics : dict of str to numpy.ndarray
        State variable -> similarity metric over its values.
    origin : dict
        The op origin of the rule's template (see :mod:`compiler.upper.expand`).
    """

    rule: Rule
    actions: np.ndarray
    location: tuple[str, str] | None
    metrics: dict[str, np.ndarray]
    origin: dict[str, Any]


def perception_of(
    rule: Rule,
    block: ResolvedInstance,
    fields: Mapping[str, Any],
    arguments: Mapping[str, ResolvedInstance],
    spaces: ScenarioSpaces,
    data_dir: Path,
    origin: dict[str, Any],
) -> Perception:
    """The metrics of one perception template, evaluated (``fields``) under ``rule``.

    Raises
    ------
    ScenarioError
        At the rule, for a condition argument (perception depends on location and actions
        only), an unknown modality or a metric that cannot be built.
    """
    if "condition" in rule.arguments:
        raise rule_error(
            rule, "condition", "perception rules can be restricted by location and actions only"
        )
    metrics: dict[str, np.ndarray] = {}
    for name, spec in dict(fields["params"].get("metrics", {})).items():
        try:
            variable = spaces.states.variable(name)
            metric = metric_from_spec(spec, variable.values, data_dir)
        except PatternError as exc:
            raise block_error(rule, block, exc.message, exc.hint) from None
        except (MetricError, OSError, ScenarioError) as exc:
            hint = f"check the parameters of {' -> '.join(block.chain)}"
            raise block_error(rule, block, str(exc), hint) from None
        metrics[name] = metric  # an array: provenance converts it in one call
    location = None
    if "location" in arguments:
        values = instance_values(arguments["location"])
        location = (str(values["variable"].value), str(values["value"].value))
    try:
        action_ids = spaces.actions.select(action_pattern(fields["actions"], spaces.actions))
    except PatternError as exc:
        raise block_error(rule, block, f"actions: {exc.message}", exc.hint) from None
    return Perception(rule, action_ids, location, metrics, origin)


def combine_perception(perceptions: list[Perception], spaces: ScenarioSpaces) -> list[Op]:
    """One ``similarity`` op per group of (actions, location values) sharing the same rules."""
    if not perceptions:
        return []
    variables = {p.location[0] for p in perceptions if p.location is not None}
    if len(variables) > 1:
        raise ScenarioError(
            f"perception rules restrict different location variables {sorted(variables)}",
            perceptions[0].rule.location,
            "use one location variable for perception rules",
        )
    cells: list[str | None] = [None]
    location_variable = variables.pop() if variables else None
    if location_variable is not None:
        cells = list(spaces.states.variable(location_variable).values)
    groups: dict[tuple[int, ...], dict[int, list[str | None]]] = {}
    for a in range(spaces.actions.size):
        for cell in cells:
            key = tuple(
                i
                for i, p in enumerate(perceptions)
                if a in set(p.actions.tolist()) and (p.location is None or p.location[1] == cell)
            )
            if key:
                groups.setdefault(key, {}).setdefault(a, []).append(cell)
    ops = []
    for key, by_action in groups.items():
        metrics, origins = _merged_metrics([perceptions[i] for i in key])
        by_cells: dict[tuple[str | None, ...], list[int]] = {}
        for a, chosen in by_action.items():
            by_cells.setdefault(tuple(chosen), []).append(a)
        for chosen, action_ids in by_cells.items():
            rows: Any = WILDCARD
            if location_variable is not None and chosen != tuple(cells):
                rows = {location_variable: list(chosen)}
            ops.append(
                Op(
                    function="similarity",
                    table="O",
                    actions=action_pattern(
                        [spaces.actions.name(a) for a in action_ids], spaces.actions
                    ),
                    rows=rows,
                    params={"metrics": metrics},
                    source=perceptions[key[0]].rule.location,
                    origin={"tier": "upper", "combined": origins},
                )
            )
    return ops


def _merged_metrics(parts: list[Perception]) -> tuple[dict[str, Any], list[dict[str, Any]]]:
    """Metrics per observed variable; a later rule for the same variable replaces an earlier.

    So a general rule (``[SpeechSilence0]``: nobody speaks) can be refined by a specific one
    (``[SpeechRecognition0, LabRegC]``), as later ``set`` ops win in the lower tier.
    """
    owner: dict[str, Perception] = {}
    for part in parts:
        for name in part.metrics:
            owner[name] = part
    metrics = {name: part.metrics[name] for name, part in owner.items()}
    used = [p for p in parts if any(owner[name] is p for name in owner)]
    return metrics, [p.origin for p in used]
