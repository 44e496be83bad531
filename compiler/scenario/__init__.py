"""Scenario YAML: variables, actions, observations, initial belief, ops, rewards and labels.

Parsing only: :func:`~compiler.scenario.document.parse_scenario` returns a located
:class:`~compiler.scenario.document.Scenario` whose ``rules:`` section is left to the upper
tier; :mod:`compiler.pipeline` expands, lowers and checks it. See ``docs/scenario-format.md``.
"""

from compiler.scenario.document import Scenario, parse_scenario
from compiler.scenario.spaces import ScenarioSpaces

__all__ = ["Scenario", "ScenarioSpaces", "parse_scenario"]
