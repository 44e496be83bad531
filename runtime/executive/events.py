"""What the executive tells its caller: the :class:`Report` of a task and small events.

The optional ``events`` callback of :class:`~runtime.executive.Executive` receives one of the
event records below as it happens (the lead's fault injection counts
:class:`PrimitiveStarted` with ``holding`` true; the 20 Hz loop of issue 13 only needs
``start`` / ``tick`` / ``report``).

Examples
--------
>>> Report(Status.DONE, steps=12, replans=1).status.value
'done'
>>> PrimitiveStarted(3, "MOVE_ABOVE", True)
PrimitiveStarted(index=3, node='MOVE_ABOVE', holding=True)
"""

from __future__ import annotations

import enum
from collections.abc import Callable
from dataclasses import dataclass

__all__ = [
    "Event",
    "EventSink",
    "MonitorFired",
    "NodeExpanded",
    "NodeFinished",
    "PlanTimeExecution",
    "PrimitiveStarted",
    "Replanned",
    "Report",
    "ScopeChanged",
    "Status",
    "TipFinished",
]


class Status(enum.Enum):
    """Where a task stands."""

    RUNNING = "running"
    DONE = "done"
    FAILED = "failed"
    CLARIFY = "clarify"


@dataclass(frozen=True)
class Report:
    """The state of the task handed to :meth:`Executive.start`.

    Attributes
    ----------
    status : Status
    steps : int
        Primitive actions (TOTE loops) started so far, re-plans and surveillance included.
    replans : int
        Execution-time re-plans (4.5.2) made so far.
    failure : str or None
        The traced failure message (3.7), for FAILED.
    question : str or None
        The question for the user, for CLARIFY.
    trace : tuple of str
        What happened, one line per event worth reading (expansions, exits, re-plans).
    """

    status: Status
    steps: int = 0
    replans: int = 0
    failure: str | None = None
    question: str | None = None
    trace: tuple[str, ...] = ()


@dataclass(frozen=True)
class Event:
    """Base of the events."""


@dataclass(frozen=True)
class NodeExpanded(Event):
    """A node was expanded into sons (their labels, ``"5 DESCEND"``)."""

    node: str
    sons: tuple[str, ...]


@dataclass(frozen=True)
class PlanTimeExecution(Event):
    """Planning is suspended to run a surveillance plan for a missing fact (4.5.1)."""

    plan: str
    fact: str


@dataclass(frozen=True)
class PrimitiveStarted(Event):
    """The ``index``-th primitive action (1-based) starts at tip ``node``."""

    index: int
    node: str
    holding: bool


@dataclass(frozen=True)
class TipFinished(Event):
    """A tip's TOTE loop exited through ``exit`` (until, while, monitor, if-fail, ...)."""

    node: str
    exit: str
    ticks: int


@dataclass(frozen=True)
class MonitorFired(Event):
    """A WHILE monitor of ``owner`` stopped holding during tip ``node``."""

    owner: str
    node: str
    condition: str


@dataclass(frozen=True)
class ScopeChanged(Event):
    """The monitors of ``node`` were established (``active``) or removed, at robot ``time``."""

    node: str
    active: bool
    time: float


@dataclass(frozen=True)
class NodeFinished(Event):
    """A node finished and its changes were checked and made actual."""

    node: str


@dataclass(frozen=True)
class Replanned(Event):
    """Execution-time planning (4.5.2): ``plan`` was planned and will run (``count``-th)."""

    plan: str
    count: int


#: The callback type.
EventSink = Callable[[Event], None]
