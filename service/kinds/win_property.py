"""WinProperty (Table 1's properties): whether a feature of the pieces, their number, the
shape, a longer line or another shared feature matters for the win.

The features: a piece feature's name (does its value matter?), `quantity`, `pattern`,
`longer`, `shared` (another shared feature wins too), `as_before` (the first rule's
features hold here too) and `free` (`FREE_FEATURES`: a picture only).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from functools import lru_cache
from itertools import chain
from typing import TYPE_CHECKING, ClassVar

from showme.schema.board import Board
from showme.schema.functions import Function, WinProperty
from showme.schema.game import GameSpec
from showme.service.kinds.base import Effect, Group, Kind
from showme.service.kinds.words import Sentence
from showme.service.knowledge.beliefs import believed, resolved
from showme.service.knowledge.geometry import Pattern, Placement
from showme.service.knowledge.variations import (
    Denotation,
    any_other,
    boards_of,
    lengthened,
    realized,
    rearranged,
    reduced,
    reshared,
    varied,
)

if TYPE_CHECKING:
    from showme.service.knowledge.learner import LearnerState
    from showme.service.knowledge.rules import Rule

#: `WinProperty(free)`, asked only as a picture: the demonstration with every feature the
#: rule believes free changed at one piece ("is this still a win?", `verification`).
FREE_FEATURES = "free"
#: The properties that are no piece feature: each is a slot of its own.
NAMED = ("quantity", "longer", "pattern", "shared", "as_before")


@lru_cache(maxsize=256)
def win_property(feature: str) -> WinProperty:
    """The function, built (validated) once: it is weighed turn after turn."""
    return WinProperty(feature=feature)


def _property(spec: GameSpec, base: Pattern, free: frozenset[str], feature: str) -> Denotation:
    if feature == "as_before":  # `free`: what the first rule's features say is free here
        changed = [c for name in sorted(free) for c in varied(spec, base, frozenset(), name)]
        return tuple(boards_of(spec, changed, like=base)), "all"
    if feature == "shared":
        return tuple(boards_of(spec, reshared(spec, base, free), like=base)), "all"
    if feature == "longer":
        if spec.owner_feature is None:
            return (), "all"
        for candidates in lengthened(spec, base):
            boards = boards_of(spec, candidates, like=base)
            if boards:
                return tuple(boards), "all"
        return (), "all"
    if feature == "quantity":
        return tuple(boards_of(spec, reduced(base), like=base)), "none"
    if feature == "pattern":
        return tuple(boards_of(spec, rearranged(spec, base), like=base)), "none"
    return tuple(boards_of(spec, varied(spec, base, free, feature), like=base)), "not_all"


def _property_shows(
    spec: GameSpec, base: Pattern, free: frozenset[str], feature: str, shown: Board | None
) -> bool:
    """As `_property`, up to the first board other than `shown`."""
    if feature == "longer":
        if spec.owner_feature is None:
            return False
        for group in lengthened(spec, base):
            boards = realized(spec, group, like=base)
            first = next(boards, None)
            if first is not None:  # the denotation is this group's boards
                return first != shown or any_other(boards, shown)
        return False
    candidates: Iterable[Sequence[Placement]]
    if feature == "as_before":
        candidates = chain.from_iterable(
            varied(spec, base, frozenset(), name) for name in sorted(free)
        )
    elif feature == "shared":
        candidates = reshared(spec, base, free)
    elif feature == "quantity":
        candidates = reduced(base)
    elif feature == "pattern":
        candidates = rearranged(spec, base)
    else:
        candidates = varied(spec, base, free, feature)
    return any_other(realized(spec, candidates, like=base), shown)


def _all_free_changed(spec: GameSpec, base: Pattern, free: frozenset[str]) -> list[Placement]:
    """The pattern with every free feature of its first piece set to another value."""
    pieces = sorted(base.pieces)
    cell, code = pieces[0]
    chars = list(code)
    for name in sorted(free):
        index = spec.feature_index(name)
        chars[index] = next(v for v in spec.feature(name).values if v != code[index])
    return [(cell, "".join(chars)), *pieces[1:]]


def _one_feature_settled(state: LearnerState, rule: Rule) -> bool:
    """Every feature of this rule is settled and exactly one of them matters: then it is
    worth asking whether any other shared feature wins the same way (shared pieces only)."""
    spec = state.spec
    if spec.owner_feature is not None or rule.carries_features():
        return False
    values = [rule.belief("property", f.name) for f in spec.piece_features()]
    return all(resolved(v) for v in values) and sum(believed(v) for v in values) == 1


def _may_carry_features(state: LearnerState, rule: Rule) -> bool:
    """A later rule may take the first rule's features in one question ("does that go
    for this way to win too?") before any feature of its own is asked."""
    features = state.spec.piece_features()
    if rule.id == 1 or not features:
        return False
    first = state.rules[0]
    return all(resolved(first.belief("property", f.name)) for f in features) and not any(
        resolved(rule.belief("property", f.name)) for f in features
    )


def _sentence(spec: GameSpec, feature: str, mine: str) -> Sentence:
    pieces = spec.piece_word + "s"
    if feature == "quantity":
        # Asked as a need, not as a cause: "is it a win because of the number?" can be
        # answered "no, because of the shape" by someone who agrees that all are needed.
        return Sentence(
            f"Do I need every one of these {pieces} to win?",
            "Yes, every one of them is needed.",
            f"No, fewer {pieces} would win too.",
            yes_means_win=False,
        )
    if feature == "pattern":
        return Sentence(
            f"Does the shape {mine} make matter for this win?",
            "Yes, the shape matters.",
            f"No, these {pieces} win however they are placed.",
            yes_means_win=False,
        )
    if feature == "as_before":
        return Sentence(
            f"Do the {pieces}' features count here as they did in my first way to win: "
            "what they share matters, the rest does not?",
            "Yes, just as before.",
            "No, not here.",
            yes_means_win=True,
        )
    if feature == "shared":
        return Sentence(
            f"If {mine} shared another feature instead, the same for all of them, "
            "would it still be a win?",
            "Yes, sharing another feature wins too.",
            "No, it has to be this one.",
            yes_means_win=True,
        )
    if feature == "longer":
        return Sentence(
            f"If I make the line longer with one more of my {pieces}, is it still a win?",
            "Yes, a longer line wins too.",
            "No, then it is no win.",
            yes_means_win=True,
        )
    return Sentence(
        f"Does the {feature} of the {pieces} matter for this win?",
        f"Yes, the {feature} matters.",
        f"No, the {feature} does not matter.",
        yes_means_win=False,
    )


class WinPropertyKind(Kind[WinProperty]):
    name = "WinProperty"
    component = "property"
    rank = 30
    pictured = True
    meanings: ClassVar[dict[str, str]] = {
        "quantity": "every one of its pieces is needed",
        "pattern": "the shape matters",
        "longer": "a longer line wins too",
        "shared": "another shared feature wins too",
        "as_before": "features count as in the first rule",
    }

    def key(self, f: WinProperty) -> tuple[str, str]:
        return "property", f.feature

    def carries_features(self, f: WinProperty) -> bool:
        return f.feature == "as_before"

    def own_denotation(
        self, f: WinProperty, spec: GameSpec, base: Pattern, free: frozenset[str]
    ) -> Denotation:
        return _property(spec, base, free, f.feature)

    def picture_groups(
        self, f: WinProperty, spec: GameSpec, placed: Pattern, free: frozenset[str]
    ) -> Sequence[Sequence[Sequence[Placement]]] | None:
        if f.feature == FREE_FEATURES:
            return [[_all_free_changed(spec, placed, free)]] if free else []
        if f.feature == "longer":
            return lengthened(spec, placed) if spec.owner_feature is not None else []
        if f.feature == "shared":
            return [reshared(spec, placed, free)]
        return None

    def own_shows(
        self,
        f: WinProperty,
        spec: GameSpec,
        base: Pattern,
        free: frozenset[str],
        shown: Board | None,
    ) -> bool:
        return _property_shows(spec, base, free, f.feature, shown)

    def verbal(self, state: LearnerState, rule: Rule, shifts: Sequence[Function]) -> list[Group]:
        found: list[Group] = [
            (self.rank, (win_property(name),)) for name in state.spec.property_features
        ]
        if _one_feature_settled(state, rule):
            found.append((50, (win_property("shared"),)))
        if _may_carry_features(state, rule):
            found.append((60, (win_property("as_before"),)))
        return found

    def picture_effects(
        self, f: WinProperty, rule: int, free: frozenset[str]
    ) -> tuple[Effect, ...]:
        if f.feature == FREE_FEATURES:
            return tuple(Effect(rule, "property", name, sign=-1) for name in sorted(free))
        return (Effect(rule, *self.key(f)),)

    def slot(self, f: WinProperty) -> str:
        return f"property:{f.feature}" if f.feature in NAMED else "property:feature"

    def label(self, f: WinProperty) -> str:
        return f"WinProperty:{f.feature}"

    def clause(self, spec: GameSpec, f: WinProperty, mine: str) -> str:
        return f"the {f.feature} changes"

    def sentence(self, spec: GameSpec, f: WinProperty, mine: str, alone: bool) -> Sentence:
        return _sentence(spec, f.feature, mine)
