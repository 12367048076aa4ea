"""Win rules (hypotheses): a demonstrated base pattern and its belief vector (eq. 1).

What a rule recognises follows from its beliefs alone: the positional closure of its
base under the ShiftBoard functions it believes (see `extension`), with every piece
feature it believes irrelevant written as a wildcard. The robot's win predicate is the
union over all rules.

The game-level beliefs change it too (`WinTerms`), each in its own way, so that no belief
is inert: a denied "a longer line wins too" makes a line win only when the cells that
would lengthen it hold none of the player's pieces (Gomoku's exactly five); a denied "the
other player's pieces elsewhere change nothing" makes it win only when those cells hold
none of the other player's; a denied "the number matters" lets one piece fewer win. A
recognised pattern writes such a condition as `~code` at a cell: the piece seen there
must not match `code` (an empty cell never does).
"""

from __future__ import annotations

from collections.abc import Collection, Mapping
from dataclasses import dataclass, field
from functools import lru_cache

from showme.schema.events import BeliefValue
from showme.schema.game import WILDCARD, GameSpec, game_spec, spec_key, spec_of
from showme.service.kinds.registry import kinds
from showme.service.knowledge.beliefs import believed, denied
from showme.service.knowledge.extension import Moves, closure
from showme.service.knowledge.geometry import Pattern, continuation

BeliefKey = tuple[str, str]
Recognised = tuple[tuple[int, str], ...]
NOT = "~"

#: Components that describe the game rather than one pattern: settled once, for all rules.
GAME_LEVEL = {
    ("permute", "any_order"),
    ("other_player", "no_effect"),
    ("property", "quantity"),
    ("property", "pattern"),
    ("property", "longer"),
    ("property", "shared"),
}


@dataclass(frozen=True, slots=True)
class WinTerms:
    """What the game-level beliefs add to every rule's patterns."""

    exact: bool = False  # a longer line is no win: its lengthening cells hold none of mine
    guarded: bool = False  # the other player's pieces at those cells spoil it
    fewer: bool = False  # the number does not matter: one piece fewer wins too
    shared: bool = False  # what one shared feature does, every shared feature does


#: What a rule's recognised set depends on besides the rule: terms, free and either features.
RecognisedKey = tuple[WinTerms, frozenset[str], frozenset[str]]


RuleKey = tuple[int, int, Pattern, tuple[tuple[BeliefKey, tuple[float, float, int, int]], ...]]
"""A rule as a value: id, player, base, and every belief as (p, confidence, yes, no), in
the order first heard (`assumed_moves` reads it)."""

#: The components whose believed positions move the pattern, and the kind of each.
MOVE_KINDS = {kind.component: kind for kind in kinds() if kind.moves_from("All") is not None}
NO_MOVES = Moves()

_DERIVED_FROM: dict[str, frozenset[str]] = {
    "_moves": frozenset(MOVE_KINDS),
    # per length of the beliefs heard first: a belief heard anew goes last, one heard
    # again keeps its place, so only a move belief changes what such a prefix holds
    "_assumed": frozenset(MOVE_KINDS),
    "_recognised": frozenset(MOVE_KINDS),  # per (terms, features): base, moves
    "_free": frozenset({"property"}),
    "_either": frozenset({"property"}),
}
"""What a rule keeps on itself, and the belief components each is derived from."""


@dataclass(frozen=True)
class Rule:
    """A rule and its beliefs, in the order first heard: the fold adds a component when
    its first answer comes and `with_belief` keeps its place (the snapshot keeps the
    order), so `assumed_moves` can tell what was heard before what."""

    id: int
    player: int
    base: Pattern
    beliefs: Mapping[BeliefKey, BeliefValue] = field(default_factory=dict)

    def belief(self, component: str, position: str) -> BeliefValue | None:
        return self.beliefs.get((component, position))

    def with_belief(self, component: str, position: str, value: BeliefValue) -> Rule:
        """The rule with one belief changed; what it derived from beliefs of another
        component is still what it derives, so the new rule keeps it (the policy weighs
        every question on rules one belief away from the current one)."""
        beliefs = dict(self.beliefs)
        beliefs[(component, position)] = value
        # A rule of this rule's fields, built as `Rule(...)` would build it (a frozen
        # dataclass's __init__ sets each field through object.__setattr__): the policy
        # makes thousands of these, one belief away, to weigh its questions.
        changed = object.__new__(Rule)
        changed.__dict__.update(id=self.id, player=self.player, base=self.base, beliefs=beliefs)
        for name, read in _DERIVED_FROM.items():
            if component not in read and name in self.__dict__:
                changed.__dict__[name] = self.__dict__[name]
        return changed

    def key(self) -> RuleKey:
        """The rule as a value, to key what is decided from it (`memo.knowledge_key`):
        its id, player, base and beliefs in the order first heard (what a question
        assumes depends on it: `assumed_moves`), each belief as the tuple of its fields (a
        pydantic model compares field by field in Python on every lookup); kept on the
        instance like what it derives."""
        found: RuleKey | None = self.__dict__.get("_key")
        if found is None:
            beliefs = tuple(
                (key, (v.p, v.confidence, v.yes, v.no)) for key, v in self.beliefs.items()
            )
            found = (self.id, self.player, self.base, beliefs)
            self.__dict__["_key"] = found
        return found

    def moves(self) -> Moves:
        # What a rule derives from its beliefs is kept on the instance: a rule is a value
        # (a belief change makes a new one), and the policy asks the same rules again and
        # again while it weighs every question.
        found: Moves | None = self.__dict__.get("_moves")
        if found is None:
            found = self._believed_moves(self.beliefs)
            self.__dict__["_moves"] = found
        return found

    def assumed_moves(self, asked: Collection[BeliefKey]) -> Moves:
        """The moves a question about the components `asked` takes for granted (the
        boards of a shift question show what a yes would make the rule recognise, these
        moves included: `denotation.shifted_patterns`). Asked again, it assumes only what
        was heard before it was first asked: a move heard since was heard on boards that
        took the asked one for granted, so assuming it would make the question rest on
        its own answer. One wrong "turned wins too", heard after a "no" on "any row" that
        the robot asks once more, would otherwise show that question turned rows as well:
        truly answered "no", the row loses its moves for a belief it never asked about."""
        order = list(self.beliefs)
        heard = [order.index(key) for key in asked if key in self.beliefs]
        if not heard:
            return self.moves()
        first = min(heard)
        kept: dict[int, Moves] = self.__dict__.setdefault("_assumed", {})
        found = kept.get(first)
        if found is None:
            found = kept[first] = self._believed_moves(order[:first])
        return found

    def _believed_moves(self, keys: Collection[BeliefKey]) -> Moves:
        """The moves believed among the components `keys`."""
        found = NO_MOVES
        for key in keys:
            kind = MOVE_KINDS.get(key[0])
            if kind is not None and believed(self.beliefs[key]):
                moved = kind.moves_from(key[1])
                found = found if moved is None else found.union(moved)
        return found

    def _derived(self, spec: GameSpec, name: str) -> frozenset[str] | None:
        kept = self.__dict__.get(name)
        return kept[1] if kept is not None and kept[0] is spec else None

    def free_features(self, spec: GameSpec) -> frozenset[str]:
        found = self._derived(spec, "_free")
        if found is None:
            found = frozenset(
                f.name for f in spec.piece_features() if denied(self.belief("property", f.name))
            )
            self.__dict__["_free"] = (spec, found)
        return found

    def members(self, spec: GameSpec) -> frozenset[Pattern]:
        return closure(self.base, self.moves(), spec.rows, spec.cols)

    def either_value(self, spec: GameSpec) -> frozenset[str]:
        """Features whose value may change, all pieces alike, and still win."""
        found = self._derived(spec, "_either")
        if found is None:
            found = frozenset(
                f.name
                for f in spec.piece_features()
                if believed(self.belief("property", f"{f.name}:either"))
            )
            self.__dict__["_either"] = (spec, found)
        return found

    def recognised(
        self,
        spec: GameSpec,
        terms: WinTerms = WinTerms(),
        features: tuple[frozenset[str], frozenset[str]] | None = None,
    ) -> frozenset[Recognised]:
        """What the rule recognises; `features` (free, either) when carried from another.
        Kept on the instance per spec, terms and features (a handful at most)."""
        free, either = features or (self.free_features(spec), self.either_value(spec))
        kept = self._recognised_by(spec)
        key = (terms, free, either)
        found = kept.get(key)
        if found is None:
            members = closure(self.base, self.moves(), spec.rows, spec.cols)
            found = _recognised(spec.name, members, free, either, terms)
            kept[key] = found
        return found

    def _recognised_by(self, spec: GameSpec) -> dict[RecognisedKey, frozenset[Recognised]]:
        kept = self.__dict__.get("_recognised")
        if kept is None or kept[0] is not spec:
            kept = (spec, {})
            self.__dict__["_recognised"] = kept
        found: dict[RecognisedKey, frozenset[Recognised]] = kept[1]
        return found

    def carries_features(self) -> bool:
        return self.id > 1 and believed(self.belief("property", "as_before"))


def shared_in(spec: GameSpec, base: Pattern) -> frozenset[str]:
    """The piece features whose value every piece of the pattern shares (kept per base:
    every rule that carries its features asks it whenever the robot's rules are read)."""
    return _shared_in(spec_key(spec), base)


@lru_cache(maxsize=1 << 12)
def _shared_in(game: str | GameSpec, base: Pattern) -> frozenset[str]:
    spec = spec_of(game)
    return frozenset(
        f.name
        for f in spec.piece_features()
        if len({code[spec.feature_index(f.name)] for _, code in base.pieces}) == 1
    )


@lru_cache(maxsize=256)
def _feature_names(game: str | GameSpec) -> frozenset[str]:
    spec = spec_of(game)
    return frozenset(f.name for f in spec.piece_features())


def carried_features(
    spec: GameSpec, rules: tuple[Rule, ...], rule: Rule, any_shared: bool | None = None
) -> tuple[frozenset[str], frozenset[str]]:
    """(free, either) for `rule` as the first rule's features say: what the pieces share
    matters as it did there (any shared feature, once that is believed), the rest is free.
    `any_shared`: whether "any shared feature wins" is believed, when the caller knows
    (`win_terms(rules).shared`; every rule would otherwise look it up again)."""
    first = rules[0]
    names = _feature_names(spec_key(spec))
    if any_shared is None:
        any_shared = believed(game_belief(rules, ("property", "shared")))
    mattered = names - first.free_features(spec)
    relevant = shared_in(spec, rule.base) & (names if any_shared else mattered)
    if not relevant and spec.owner_feature is None and (any_shared or mattered):
        return frozenset(), frozenset()  # what counts is not shared here: only these pieces
    either = relevant if any_shared else first.either_value(spec) & relevant
    return names - relevant, either


def rule_features(
    spec: GameSpec, rules: tuple[Rule, ...], rule: Rule, any_shared: bool | None = None
) -> tuple[frozenset[str], frozenset[str]]:
    """(free, either) of a rule: its own beliefs, or carried from the first rule."""
    if rule.carries_features():
        return carried_features(spec, rules, rule, any_shared)
    return rule.free_features(spec), rule.either_value(spec)


def game_belief(rules: tuple[Rule, ...], key: BeliefKey) -> BeliefValue | None:
    """A game-level belief: held by the latest rule that heard about it."""
    for rule in reversed(rules):
        value = rule.belief(*key)
        if value is not None:
            return value
    return None


def win_terms(rules: tuple[Rule, ...]) -> WinTerms:
    return WinTerms(
        exact=denied(game_belief(rules, ("property", "longer"))),
        guarded=denied(game_belief(rules, ("other_player", "no_effect"))),
        fewer=denied(game_belief(rules, ("property", "quantity"))),
        shared=believed(game_belief(rules, ("property", "shared"))),
    )


def _every_feature(spec: GameSpec, pattern: Recognised, free: frozenset[str]) -> set[Recognised]:
    """A pattern that wins by one shared feature, written for every value of every
    feature (Quarto: all tall wins, so all dark, all round, ... win too)."""
    if len(free) != len(spec.piece_features()) - 1:
        return set()
    width = len(spec.features)
    found = set()
    for feature in spec.piece_features():
        index = spec.feature_index(feature.name)
        for value in feature.values:
            code = "".join(value if i == index else WILDCARD for i in range(width))
            found.add(tuple((cell, code) for cell, _ in pattern))
    return found


def _owner_code(spec: GameSpec, code: str, other: bool) -> str:
    """`code`'s owner (or the other player) with every other feature a wildcard."""
    index = spec.feature_index(spec.owner_feature or "")
    owner = code[index]
    if other:
        owner = next(v for v in spec.feature(spec.owner_feature or "").values if v != owner)
    return "".join(owner if i == index else WILDCARD for i in range(len(spec.features)))


def _conditions(spec: GameSpec, member: Pattern, terms: WinTerms) -> list[tuple[int, str]]:
    if spec.owner_feature is None or not (terms.exact or terms.guarded):
        return []
    code = next(iter(member.pieces))[1]
    ends = continuation(member, spec.rows, spec.cols)
    found = []
    if terms.exact:
        found += [(end, NOT + _owner_code(spec, code, other=False)) for end in ends]
    if terms.guarded:
        found += [(end, NOT + _owner_code(spec, code, other=True)) for end in ends]
    return found


@lru_cache(maxsize=1 << 14)
def _recognised(
    game: str,
    members: frozenset[Pattern],
    free: frozenset[str],
    either: frozenset[str],
    terms: WinTerms,
) -> frozenset[Recognised]:
    """What the members of a closure recognise. Kept per closure, not per base: under
    Translate(All) every translation of a base has the same closure (the same object,
    `extension._shape_closure`, whose hash a frozenset keeps), so a line demonstrated in
    another place costs a lookup, not its conditions worked out for every member again."""
    spec = game_spec(game)
    indices = sorted(spec.feature_index(name) for name in free)
    found: set[Recognised] = set()
    for member in members:
        shown = {generalise(member.key(), indices)}
        for name in sorted(either):
            index = spec.feature_index(name)
            shown |= {with_value(p, index, v) for p in shown for v in spec.feature(name).values}
        if terms.shared:
            shown |= {q for p in shown for q in _every_feature(spec, p, free)}
        if terms.fewer and len(member.pieces) > 1:
            shown |= {tuple(q for q in p if q != piece) for p in shown for piece in p}
        extra = _conditions(spec, member, terms)
        found |= {tuple(sorted((*p, *extra))) for p in shown}
    return frozenset(found)


def with_value(pieces: Recognised, index: int, value: str) -> Recognised:
    """The pattern with one feature set to `value` in every piece."""
    return tuple((cell, code[:index] + value + code[index + 1 :]) for cell, code in pieces)


def generalise(pieces: Recognised, free_indices: list[int]) -> Recognised:
    if not free_indices:
        return pieces
    out = []
    for cell, piece in pieces:
        chars = list(piece)
        for index in free_indices:
            chars[index] = WILDCARD
        out.append((cell, "".join(chars)))
    return tuple(out)


def recognised_patterns(spec: GameSpec, rules: tuple[Rule, ...]) -> frozenset[Recognised]:
    terms = win_terms(rules)
    if len(rules) == 1:  # the one rule's set as it keeps it (the policy counts it often)
        (rule,) = rules
        return rule.recognised(spec, terms, rule_features(spec, rules, rule, terms.shared))
    found: set[Recognised] = set()
    for rule in rules:
        found |= rule.recognised(spec, terms, rule_features(spec, rules, rule, terms.shared))
    return frozenset(found)


def piece_matches(spec_code: str, piece: str) -> bool:
    return all(s in (WILDCARD, p) for s, p in zip(spec_code, piece, strict=True))


def _holds(tops: Mapping[int, str], cell: int, code: str) -> bool:
    if code.startswith(NOT):
        return cell not in tops or not piece_matches(code[1:], tops[cell])
    return cell in tops and piece_matches(code, tops[cell])


def recognises_board(tops: Mapping[int, str], patterns: frozenset[Recognised]) -> bool:
    """The robot's win predicate on what a board shows (the top piece of every cell)."""
    return any(all(_holds(tops, cell, code) for cell, code in pattern) for pattern in patterns)
