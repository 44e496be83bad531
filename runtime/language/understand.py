"""From a command to what the executive starts: references, destination, missing steps.

:func:`understand` parses the command (:mod:`runtime.language.grammar`), resolves its object
(:mod:`runtime.language.reference`) and destination (:mod:`runtime.language.destination`)
in the world model, and supplies the steps the user did not say (seed 003, 6 c): each action
has preconditions, and a step that makes one true is *inferred* unless the world already
satisfies it.

====================  ==================================  =========================================
action                args                                inferred when
====================  ==================================  =========================================
PUT(OBJ, DEST,        the object, the surface, the box    PUTDOWN of another held object;
TARGET)               centre it goes to                   PICKUP OBJ unless OBJ is in the hand
PICKUP(OBJ)           the object                          PUTDOWN of another held object
PUTDOWN(OBJ, DEST,    the held object, where it goes      (OBJ must be in the hand: otherwise a
TARGET)               (default: the surface under it)     PUTDOWN with a place is a PUT)
PUSH(OBJ, DEST,        the object, the surface it slides   PUTDOWN of a held object
TARGET)               on, the box centre it slides to
====================  ==================================  =========================================

A heavy object stays a PUT: the executive's plans choose PUSH or TRANSFER (seed 003, 3.4).
When the sentence has several readings, the first one (in the grammar's order) the world
resolves is kept; when none resolves, the first reading's question or error is the answer.
"""

from __future__ import annotations

from runtime.language.destination import Destinations
from runtime.language.grammar import parse_all
from runtime.language.reference import Resolver, mention
from runtime.language.scene import Scene, World
from runtime.language.structure import RELATION_WORDS, Clarify, Command, Understood
from runtime.language.words import CommandError, at
from runtime.world.geometry import Vector

#: Where a question about a missing destination suggests putting things.
EXAMPLE_PLACES = 3


class _Interpreter:
    """One command in one scene."""

    def __init__(self, world: World) -> None:
        self.world = world
        self.scene = Scene(world)
        self.resolver = Resolver(self.scene)
        self.destinations = Destinations(self.resolver)

    def ask_where(self, verb: str, obj: str) -> Clarify:
        places = list(self.scene.surfaces)
        shown = ", ".join(f"on the {p}" for p in places[:EXAMPLE_PLACES])
        if verb == "PUSH":
            directions = ("to the left", "to the right", "to the front", "to the back")
            return Clarify(
                f"Where should I push {mention(obj)}? ({', '.join(directions[:-1])} or "
                f"{directions[-1]}, or next to something)",
                directions,
            )
        return Clarify(f"Where should I put {mention(obj)}? (e.g. {shown})", tuple(places))

    def destination(self, command: Command, obj: str) -> tuple[str, Vector, str] | Clarify:
        """DEST, TARGET and the canonical words of the destination."""
        destination = command.destination
        if destination is None:
            return self._put_down_here(obj, command)
        found = self.destinations.target(obj, destination)
        if isinstance(found, Clarify):
            return found
        dest, target = found
        landmark = destination.landmark
        if landmark is None:
            words = f"TO THE {destination.relation}"
        elif hasattr(landmark, "part"):
            words = f"AT {landmark.part.replace('_', ' ')} OF {dest}"
        elif destination.relation in ("ON", "IN", "TO", "AT") and dest in self.scene.surfaces:
            words = f"ON {dest}"
        else:
            relation = "NEAR" if destination.relation in ("AT", "TO") else destination.relation
            named = self.resolver.resolve(landmark, surfaces=True)
            words = f"{RELATION_WORDS[relation].upper()} {named} ON {dest}"
        return dest, target, words

    def _put_down_here(self, obj: str, command: Command) -> tuple[str, Vector, str]:
        """PUTDOWN without a place: on the surface under the object, where it is if it fits."""
        thing = self.scene.objects[obj]
        surface = self.scene.surface_under(thing) if thing.box is not None else None
        if surface is None and thing.box is not None:
            centre = thing.box.center
            below = [
                name
                for name, s in self.scene.surfaces.items()
                if s.box is not None
                and s.box.outside_top(centre) == 0
                and s.box.high[2] <= thing.box.low[2] + 1e-6
            ]
            surface = max(below, key=lambda n: self.scene.surfaces[n].box.high[2], default=None)  # type: ignore[union-attr]
        if surface is None:
            raise CommandError(
                f"{obj} is not above a surface",
                at(command.obj.column),
                hint="say where, e.g. 'on the table'",
            )
        location = self.world.location(obj)
        if location is not None:
            top = self.world.surface_top(surface)
            half = thing.box.high[2] - thing.box.center[2] if thing.box is not None else 0.0
            here = (location[0], location[1], round(top + half, 4))
            if self.scene.fits(obj, surface, here):
                return surface, here, f"ON {surface}"
        spot = self.world.free_spot(surface, obj)
        if spot is None:
            raise CommandError(f"no room for {obj} on the {surface}", at(command.obj.column))
        return surface, tuple(round(v, 4) for v in spot), f"ON {surface}"  # type: ignore[return-value]

    def understand(self, command: Command) -> Understood | Clarify:
        """Resolve one reading."""
        obj = self.resolver.resolve(command.obj)
        if isinstance(obj, Clarify):
            return obj
        held = self.world.held()
        verb = command.verb
        if verb == "PUTDOWN" and held != obj:
            if command.destination is None:
                raise CommandError(
                    f"{obj} is not in the hand, so it cannot be put down",
                    at(command.obj.column),
                    hint=f"say where, e.g. 'put the {self.scene.objects[obj].cls} on the shelf'",
                )
            verb = "PUT"
        inferred: list[str] = []
        if held is not None and held != obj and verb in ("PUT", "PICKUP", "PUSH"):
            inferred.append(f"PUTDOWN {held}")
        if verb == "PICKUP":
            return Understood(
                "PICKUP", {"OBJ": obj}, tuple(inferred), f"PICKUP {obj}", command.notes
            )
        if verb == "PUSH" and held == obj:
            inferred.append(f"PUTDOWN {obj}")
        if command.destination is None and verb in ("PUT", "PUSH"):
            return self.ask_where(verb, obj)
        found = self.destination(command, obj)
        if isinstance(found, Clarify):
            return found
        dest, target, words = found
        if verb == "PUT" and held != obj:
            inferred.append(f"PICKUP {obj}")
        args: dict[str, object] = {"OBJ": obj, "DEST": dest, "TARGET": target}
        return Understood(verb, args, tuple(inferred), f"{verb} {obj} {words}", command.notes)


def understand(text: str, world: World) -> Understood | Clarify:
    """Understand a command in the world: what to start, or what to ask.

    Parameters
    ----------
    text : str
        The command, e.g. ``"Put Rock #12 on the shelf"``.
    world : World
        The world model (:class:`runtime.world.WorldModel`).

    Returns
    -------
    Understood or Clarify

    Raises
    ------
    CommandError
        (a :class:`~compiler.errors.PomdpcError`) located at ``command:1:COL`` for words it
        cannot read, sentences it cannot parse, references to nothing in the scene and places
        where the object does not fit.

    Examples
    --------
    >>> from runtime.world import WorldModel, load_world
    >>> world = WorldModel(load_world("scenarios/worlds/rocks.yaml"))
    >>> done = understand("Put Rock #12 on the shelf", world)
    >>> done.action, done.args["OBJ"], done.args["DEST"], done.inferred
    ('PUT', 'Rock #12', 'shelf', ('PICKUP Rock #12',))
    >>> print(understand("pick up the rock", world).question)  # doctest: +NORMALIZE_WHITESPACE
    Which rock do you mean: Rock #3 (the big one near the small bar),
    Rock #7 (the small one near the block) or Rock #12 (the middle-sized one near the big bar)?
    """
    interpreter = _Interpreter(world)
    names = [*world.objects(), *world.surfaces()]
    readings = parse_all(text, names)
    first: Clarify | CommandError | None = None
    for reading in readings:
        try:
            answer = interpreter.understand(reading)
        except CommandError as error:
            answer = error
        if isinstance(answer, Understood):
            return answer
        if first is None:
            first = answer
    if isinstance(first, CommandError):
        raise first
    assert first is not None
    return Clarify(first.question, first.candidates, readings[0].notes)
