"""Scenario YAML: variables, actions, observations, initial belief, ops, rewards and labels.

Parsing only: :func:`~compiler.scenario.document.load_scenario` returns a located
:class:`~compiler.scenario.document.Scenario`; the rules section is left to the upper tier.
See ``docs/scenario-format.md``.
"""

from compiler.scenario.document import (
    compile_file,
    compile_scenario,
    compile_text,
    load_scenario,
    scenario_from_node,
)

__all__ = [
    "compile_file",
    "compile_scenario",
    "compile_text",
    "load_scenario",
    "scenario_from_node",
]
