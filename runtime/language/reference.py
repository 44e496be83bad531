"""Resolving a noun group to one thing of the scene, or a question (seed 003, section 6 a).

The degree to which a thing is what a noun group describes is the fuzzy AND (minimum) of:

* its class membership (:func:`runtime.language.fuzzy.mu_class`), or, for a proper name
  (``Rock #12``, ``rock number 12``), 1 when the thing's name has that number and class and
  0 otherwise;
* each adjective's degree among the thing's peers (the other members of the noun's class);
* each relative clause's degree, ``sup over landmarks L of min(mu_landmark(L),
  mu_relation(thing, L))``: ``the rock near the bar`` is the rock nearest to *some* bar, as
  much as that thing is a bar (Zadeh's sup-min composition).

The referent is the thing of the highest degree when that degree is at least :data:`FLOOR`
and exceeds every other thing's by :data:`MARGIN`. When other things come within the margin
of the best (whatever their degree) the answer is a
:class:`~runtime.language.structure.Clarify` naming them all with the features that tell
them apart; when no thing reaches the floor, a :class:`CommandError` at
the noun group's column lists what is there.

Examples
--------
>>> natural_key("Rock #12") > natural_key("Rock #3")
True
"""

from __future__ import annotations

import re
from collections.abc import Sequence

from runtime.language.fuzzy import NEAR_HALF, mu_class
from runtime.language.lexicon import NOUNS, NUMBER_WORDS
from runtime.language.memberships import adjective_degree, linear_size, relation_degree
from runtime.language.scene import Scene, Thing
from runtime.language.structure import RELATION_WORDS, Clarify, NounGroup
from runtime.language.words import CommandError, at, split_words

#: The least degree a referent must have ("at least as true as false").
FLOOR = 0.5
#: How much the referent's degree must exceed the next thing's; closer is ambiguous.
MARGIN = 0.25
#: Linear sizes of candidates must differ by this factor for "the big one" to tell them apart.
SIZE_CONTRAST = 1.15


def natural_key(name: str) -> tuple[object, ...]:
    """Sort key that orders numbers by value: Rock #3 < Rock #7 < Rock #12."""
    return tuple(int(p) if p.isdigit() else p.lower() for p in re.split(r"(\d+)", name))


def _name_numbers(name: str) -> set[str]:
    numbers = set()
    for word in split_words(name):
        if word.text.isdigit():
            numbers.add(str(int(word.text)))
        elif word.text in NUMBER_WORDS:
            numbers.add(NUMBER_WORDS[word.text])
    return numbers


def mention(name: str) -> str:
    """How a question names a thing: a proper name as it is, a common one with ``the``.

    Examples
    --------
    >>> mention("Rock #12"), mention("big bar")
    ('Rock #12', 'the big bar')
    """
    return name if any(c.isdigit() or c.isupper() for c in name) else f"the {name}"


def phrase(group: NounGroup) -> str:
    """The noun group in words, for messages: ``Rock #99``, ``red cup near the bar``.

    Examples
    --------
    >>> phrase(NounGroup(noun="rock", number="99")), phrase(NounGroup(noun="lamp"))
    ('Rock #99', 'lamp')
    """
    if group.number is not None and group.noun is not None:
        noun = "thing" if group.noun == "*" else group.noun
        words = f"{noun.capitalize()} #{group.number}"
    else:
        words = group.head()
    for relation in group.relations:
        words += f" {RELATION_WORDS[relation.relation]} the {phrase(relation.landmark)}"
    return words


class Resolver:
    """Degrees of scene things for noun groups, and the choice of a referent.

    Parameters
    ----------
    scene : Scene
    """

    def __init__(self, scene: Scene) -> None:
        self.scene = scene

    def _class_degree(self, group: NounGroup, thing: Thing) -> float:
        if group.name is not None:
            wanted = {w.text for w in split_words(group.name)}
            return 1.0 if wanted <= {w.text for w in split_words(thing.name)} else 0.0
        assert group.noun is not None
        if group.number is not None:
            number = str(int(group.number))
            named_class = any(NOUNS.get(w.text) == group.noun for w in split_words(thing.name))
            is_class = group.noun == "*" or named_class or thing.cls == group.noun
            return 1.0 if is_class and number in _name_numbers(thing.name) else 0.0
        return mu_class(group.noun, thing.cls)

    def peers(self, group: NounGroup, thing: Thing) -> list[Thing]:
        """The members of the noun's class of the same kind as ``thing`` (object or surface)."""
        noun = group.noun if group.noun is not None and group.number is None else thing.cls
        pool = self.scene.surfaces.values() if thing.is_surface else self.scene.objects.values()
        return [t for t in pool if mu_class(noun, t.cls) >= FLOOR]

    def degree(self, group: NounGroup, thing: Thing) -> float:
        """Degree to which ``thing`` is what ``group`` describes (pronouns excluded).

        Returns
        -------
        float
            In [0, 1].
        """
        degree = self._class_degree(group, thing)
        if degree == 0.0:
            return 0.0
        if group.adjectives:
            peers = self.peers(group, thing)
            for adjective in group.adjectives:
                degree = min(degree, adjective_degree(self.scene, adjective, thing, peers))
        for relation in group.relations:
            best = 0.0
            for landmark in self.scene.things():
                if landmark.name == thing.name:
                    continue
                of_landmark = self.degree(relation.landmark, landmark)
                if of_landmark <= best:
                    continue
                related = relation_degree(relation.relation, thing.box, landmark.box)
                best = max(best, min(of_landmark, related))
            degree = min(degree, best)
        return degree

    def ranked(self, group: NounGroup, pool: Sequence[Thing]) -> list[tuple[Thing, float]]:
        """Every thing of ``pool`` with its degree, highest first (names in natural order)."""
        scored = [(thing, self.degree(group, thing)) for thing in pool]
        return sorted(scored, key=lambda pair: (-pair[1], natural_key(pair[0].name)))

    def resolve(self, group: NounGroup, surfaces: bool = False) -> str | Clarify:
        """The one thing ``group`` refers to, or the question that would settle it.

        Parameters
        ----------
        group : NounGroup
        surfaces : bool
            Whether surfaces may be meant (landmarks: ``on the shelf``) or objects only.

        Returns
        -------
        str or Clarify
            The thing's name, or the question.

        Raises
        ------
        CommandError
            When nothing in the scene is what the group describes, at its column.
        """
        if group.is_pronoun:
            held = self.scene.world.held()
            if held is None:
                raise CommandError(
                    "'it' means the object in the hand, and the hand is empty",
                    at(group.column),
                    hint="name the object, e.g. 'the cup'",
                )
            return held
        pool = self.scene.things() if surfaces else list(self.scene.objects.values())
        ranked = self.ranked(group, pool)
        best = ranked[0][1] if ranked else 0.0
        if best < FLOOR:
            raise self._nothing(group, pool)
        second = ranked[1][1] if len(ranked) > 1 else 0.0
        if best - second >= MARGIN:
            return ranked[0][0].name
        close = [t for t, d in ranked if d > best - MARGIN and d > 0.0]
        return self.question(group, close)

    def _nothing(self, group: NounGroup, pool: Sequence[Thing]) -> CommandError:
        noun = group.noun if group.noun not in (None, "*") else None
        members = [t.name for t in pool if noun is not None and mu_class(noun, t.cls) == 1.0]
        if members:
            label = f"{noun}s" if len(members) > 1 else noun
        else:
            members = [t.name for t in pool if not t.is_surface] or [t.name for t in pool]
            label = "objects"
        names = ", ".join(sorted(members, key=natural_key))
        return CommandError(f"no {phrase(group)} here", at(group.column), hint=f"{label}: {names}")

    def question(self, group: NounGroup, candidates: Sequence[Thing]) -> Clarify:
        """The question that tells ``candidates`` apart: "Which rock do you mean: ...?"."""
        ordered = sorted(candidates, key=lambda t: natural_key(t.name))
        described = []
        for thing in ordered:
            features = self.features(thing, ordered)
            described.append(f"{thing.name} ({features})" if features else thing.name)
        listing = ", ".join(described[:-1]) + " or " + described[-1]
        noun = "object" if group.noun in (None, "*") else group.noun
        return Clarify(
            f"Which {noun} do you mean: {listing}?",
            tuple(t.name for t in ordered),
        )

    def features(self, thing: Thing, candidates: Sequence[Thing]) -> str:
        """What sets ``thing`` apart among ``candidates``: ``the big one near the cup``.

        Size (the big, small or middle-sized one, when the sizes differ by
        :data:`SIZE_CONTRAST`), then place: the surface it is on when that is not where the
        others are, else the nearest other object within ``NEAR_HALF``, else left or right.
        """
        size = ""
        if not thing.is_surface and len(candidates) > 1:
            sizes = {t.name: linear_size(self.scene, t) for t in candidates if not t.is_surface}
            if len(sizes) == len(candidates) and max(sizes.values()) >= SIZE_CONTRAST * min(
                sizes.values()
            ):
                mine = sizes[thing.name]
                if mine == max(sizes.values()):
                    size = "the big one"
                elif mine == min(sizes.values()):
                    size = "the small one"
                else:
                    size = "the middle-sized one"
        place = self._place(thing, candidates)
        if size and place:
            return f"{size} {place}"
        return size or (f"the one {place}" if place else "")

    def _place(self, thing: Thing, candidates: Sequence[Thing]) -> str:
        if thing.box is None:
            return "whose place is not known"
        surface = self.scene.surface_under(thing)
        others_on = {self.scene.surface_under(t) for t in candidates if t.name != thing.name}
        if surface is not None and surface not in others_on:
            return f"on the {surface}"
        names = {t.name for t in candidates}
        near = [
            (thing.box.gap(o.box), o)
            for o in self.scene.objects.values()
            if o.name not in names and o.box is not None
        ]
        near = [pair for pair in near if pair[0] < NEAR_HALF]
        if near:
            landmark = min(near, key=lambda pair: pair[0])[1]
            same_class = [o for o in self.scene.objects.values() if o.cls == landmark.cls]
            label = f"the {landmark.cls}" if len(same_class) == 1 else mention(landmark.name)
            return f"near {label}"
        placed = [t for t in candidates if t.box is not None]
        ys = sorted(t.box.center[1] for t in placed)  # type: ignore[union-attr]
        if len(ys) > 1 and ys[-1] - ys[0] > 0.05:
            y = thing.box.center[1]
            if y == ys[-1]:
                return "on the left"
            if y == ys[0]:
                return "on the right"
            return "in the middle"
        return ""
