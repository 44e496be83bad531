"""The executive of seed 003: skeleton plans, procedural nets, TOTE execution (issue 12).

One symbolic action ("PUT Rock #12 ON shelf") becomes sensor-controlled primitive motions:

* :mod:`~runtime.executive.plans`: the skeleton plan YAML format (docs/plan-format.md),
  checked at load time with located errors; :mod:`~runtime.executive.expressions`,
  :mod:`~runtime.executive.tokens`, :mod:`~runtime.executive.statements`: the safe language
  of conditions and statements; :mod:`~runtime.executive.vocabulary`: THE table of names;
* :mod:`~runtime.executive.net`: the procedural net, breadth-first expansion (Figures 10-11);
* :mod:`~runtime.executive.planner`: expanding nodes against the world model as seen before
  them (context dependency, forward and backward planning);
* :mod:`~runtime.executive.tote`, :mod:`~runtime.executive.monitors`: TOTE loops and the
  scopes of WHILE monitors; :mod:`~runtime.executive.execution`: the :class:`Executive`;
* :mod:`~runtime.executive.robot`: the seam to a robot (the pybullet arm, a test robot).

Examples
--------
>>> library = load_plans("building_blocks/plans")
>>> "PUT" in library, library["PUT"].args
(True, ('OBJ', 'DEST', 'TARGET'))
"""

from runtime.executive.events import (
    Event,
    MonitorFired,
    NodeExpanded,
    NodeFinished,
    PlanTimeExecution,
    PrimitiveStarted,
    Replanned,
    Report,
    ScopeChanged,
    Status,
    TipFinished,
)
from runtime.executive.execution import MAX_REPLANS, MAX_RETRIES, Executive
from runtime.executive.net import Node, ProceduralNet
from runtime.executive.planner import Planner
from runtime.executive.plans import Plan, PlanError, PlanLibrary, load_plans, parse_plans
from runtime.executive.robot import PRIMITIVES, Primitive, Readings, Robot
from runtime.executive.vocabulary import FUNCTIONS

__all__ = [
    "FUNCTIONS",
    "MAX_REPLANS",
    "MAX_RETRIES",
    "PRIMITIVES",
    "Event",
    "Executive",
    "MonitorFired",
    "Node",
    "NodeExpanded",
    "NodeFinished",
    "Plan",
    "PlanError",
    "PlanLibrary",
    "PlanTimeExecution",
    "Planner",
    "Primitive",
    "PrimitiveStarted",
    "ProceduralNet",
    "Readings",
    "Replanned",
    "Report",
    "Robot",
    "ScopeChanged",
    "Status",
    "TipFinished",
    "load_plans",
    "parse_plans",
]
