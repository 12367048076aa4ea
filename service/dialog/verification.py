"""Verification: before the robot leaves a rule (asks for another way to win, or says
goodbye), it checks the beliefs that widen what it recognises, that may well be wrong for
the answers they heard, and that much depends on, with one concrete board those beliefs
imply, shown as a picture ("is this a win?"), rather than the same words again.

A wrong "yes" that agrees with the prior looks exactly like a true one, and asking
everything twice would double every session; so each belief is weighed by its chance of
being wrong (`chance_wrong`, each answer assumed wrong with `ASSUMED_ERROR`) times the
share of the predicate it controls, and only those worth `VERIFY_VALUE` are pictured: the
rule's picture (moved and turned) and the game's (longer, the other player's piece),
grouped into one board below `Doubt.group_below`. How a picture that agrees or disagrees
is counted, why a contradicted move is pictured alone, revisiting an earlier rule, and
hearing "no other way to win" twice: docs/design.md section 10.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from functools import lru_cache

from showme.schema.acts import RequestInfo, RobotAct
from showme.schema.events import BeliefValue
from showme.schema.functions import (
    ANGLES,
    AddPiece,
    Function,
    RemovePiece,
    ReplacePieces,
    Rotate,
    Translate,
    WinProperty,
)
from showme.service.dialog.actions import Candidate, Effect, doubtful, effects_of, prior_of
from showme.service.kinds.registry import kinds
from showme.service.kinds.win_property import FREE_FEATURES
from showme.service.knowledge.beliefs import believed, conflicting, denied, resolved, update
from showme.service.knowledge.denotation import denote, pictures
from showme.service.knowledge.extension import Moves, closure
from showme.service.knowledge.geometry import Pattern, offsets, rotate, translate
from showme.service.knowledge.learner import LearnerState
from showme.service.knowledge.rules import Recognised, Rule, game_belief, recognised_patterns

#: How often the robot assumes a teacher's yes or no is wrong.
ASSUMED_ERROR = 0.1
#: Check a belief when (chance its one answer was wrong) x (share of the predicate it
#: controls) is at least this: a "yes" agreeing with a 0.8 prior (2.7 % wrong) that
#: decides half of what the robot recognises is worth a look.
VERIFY_VALUE = 0.01


@dataclass(frozen=True)
class Doubt:
    """How much the robot doubts its teacher: the error it assumes of each yes or no
    (`chance_wrong`), and what (chance wrong) x (stake) a belief must reach to be checked.
    `best` holds the constants; the `learned` policy estimates the error of the teacher
    it is talking to from the dialog so far (`learned_policy.Params.doubt`)."""

    error: float = ASSUMED_ERROR
    threshold: float = VERIFY_VALUE
    #: A belief deciding at least this share of what is recognised is also checked
    #: whenever `best`'s own doubt would check it: a floor under a lower estimated
    #: error, for the beliefs whose loss costs most (a stake is at most 1, so the
    #: default never applies and `best` is unchanged).
    keep_stake: float = 1e9
    #: Show the rule's picture and the game's as one while the chance that any belief
    #: the one picture checks is wrong stays below this (`_grouped_picture`); 0: never,
    #: as `best`.
    group_below: float = 0.0


#: How many places a picture may try before it gives up (each is a filler search).
PLACES = 24

BeliefKey = tuple[str, str]
TRANSLATE: BeliefKey = ("translate", "All")
ROTATE: BeliefKey = ("rotate", "All")
LONGER: BeliefKey = ("property", "longer")
OTHER_PLAYER: BeliefKey = ("other_player", "no_effect")


def chance_wrong(prior: float, value: BeliefValue, error: float = ASSUMED_ERROR) -> float:
    """P(the belief as held is wrong | the answers it heard), the prior being on yes
    (Bayes, each answer wrong with `error`): at `ASSUMED_ERROR`, 4.5 % after one yes
    agreeing with a 0.7 prior, 4.7 % after two noes against a 0.8 one, 0.5 % after two
    agreeing yeses."""
    e = error
    if_yes = prior * (1 - e) ** value.yes * e**value.no
    if_no = (1 - prior) * e**value.yes * (1 - e) ** value.no
    yes = if_yes / (if_yes + if_no)
    return 1 - yes if believed(value) else yes


def _flipped(
    rules: tuple[Rule, ...], flips: list[tuple[Rule, BeliefKey, BeliefValue]]
) -> tuple[Rule, ...]:
    changed = list(rules)
    for holder, key, value in flips:
        other = update(BeliefValue(), not believed(value), 1.0)
        changed[holder.id - 1] = changed[holder.id - 1].with_belief(*key, other)
    return tuple(changed)


def stake(state: LearnerState, holder: Rule, key: BeliefKey, value: BeliefValue) -> float:
    """The share of what the robot recognises that this belief decides: patterns that
    appear or vanish when it flips, over all patterns either way."""
    now = state.recognised()
    flipped = recognised_patterns(state.spec, _flipped(state.rules, [(holder, key, value)]))
    union = now | flipped
    return len(now ^ flipped) / len(union) if union else 0.0


def widens(state: LearnerState, key: BeliefKey, value: BeliefValue) -> bool:
    """Whether the belief as held makes the robot recognise more."""
    features = {f.name for f in state.spec.piece_features()}
    if key == ("property", "quantity") or (key[0] == "property" and key[1] in features):
        return not believed(value)  # the number, the feature, does not matter: wider
    return believed(value)


def _worth_checking(
    state: LearnerState, holder: Rule, key: BeliefKey, doubt: Doubt
) -> BeliefValue | None:
    """The belief, when it widens and may well be wrong for how much depends on it."""
    value = holder.belief(*key)
    if value is None or not resolved(value) or not widens(state, key, value):
        return None
    prior = prior_of(state, *key)
    wrong = chance_wrong(prior, value, doubt.error)
    floor = doubt.keep_stake <= 1.0  # `best`'s doubt for a high stake (`Doubt.keep_stake`)
    wrong_best = chance_wrong(prior, value, ASSUMED_ERROR) if floor else 0.0
    if wrong < doubt.threshold and wrong_best < VERIFY_VALUE:
        return None  # the stake is at most 1: no need to count patterns
    share = stake(state, holder, key, value)
    if wrong * share >= doubt.threshold:
        return value
    kept = floor and share >= doubt.keep_stake and wrong_best * share >= VERIFY_VALUE
    return value if kept else None


def _cells(patterns: frozenset[Recognised]) -> set[tuple[int, ...]]:
    return {tuple(sorted(c for c, code in p if not code.startswith("~"))) for p in patterns}


def _moved(state: LearnerState, pattern: Pattern, move: bool) -> list[tuple[int, int] | None]:
    """The offsets a picture may move `pattern` by, farthest first ([None]: not moved)."""
    if not move:
        return [None]
    found = sorted(
        offsets(pattern, state.spec.rows, state.spec.cols),
        key=lambda o: (-abs(o[0]) - abs(o[1]), o),
    )
    return list[tuple[int, int] | None](found)


def _places(
    state: LearnerState, rule: Rule, turn: bool, move: bool
) -> Iterator[tuple[tuple[Function, ...], Pattern]]:
    """Every place a picture may show the rule's pattern, with the functions that put it
    there (applied in order): moved then turned about its pivot, or turned then moved (a
    diagonal that cannot move on a 4x4 board turns into a row that can). Each picture
    checks all it is about: moved, and turned too when both are asked."""
    spec = state.spec
    angles: list[int | None] = list(ANGLES) if turn else [None]
    for shift in _moved(state, rule.base, move):
        moved = rule.base if shift is None else translate(rule.base, shift, spec.rows, spec.cols)
        for angle in angles:
            if moved is None:
                continue
            placed = moved if angle is None else rotate(moved, angle, spec.rows, spec.cols)
            if placed is None or (placed == rule.base and (shift or angle)):
                continue
            first: list[Function] = [] if shift is None else [Translate(offset=shift)]
            yield (*first, *([] if angle is None else [Rotate(angle=angle)])), placed
    if not (turn and move):
        return
    for angle in ANGLES:
        turned = rotate(rule.base, angle, spec.rows, spec.cols)
        for shift in _moved(state, turned, move) if turned is not None else []:
            assert turned is not None and shift is not None
            placed = translate(turned, shift, spec.rows, spec.cols)
            if placed is not None and placed != rule.base:
                yield (Rotate(angle=angle), Translate(offset=shift)), placed


@lru_cache(maxsize=1 << 12)
def _picture_question(player: int, rule: int, functions: tuple[Function, ...]) -> RequestInfo:
    """A picture's question, built (validated) once: the same few are weighed turn after
    turn, place after place."""
    return RequestInfo(player=player, rule=rule, functions=functions, win_value=True, visual=True)


def _ask(state: LearnerState, rule: Rule, functions: tuple[Function, ...]) -> Candidate | None:
    act = _picture_question(rule.player, rule.id, functions)
    if (rule.id, act.formal()) in state.asked:
        return None
    boards, _ = denote(state, act)
    return Candidate(act, "verify", effects_of(state, act)) if len(boards) == 1 else None


#: What the rule's picture checks: turned, moved, and its feature function.
RuleChecks = tuple[bool, bool, tuple[Function, ...]]


def _rule_checks(state: LearnerState, rule: Rule, doubt: Doubt) -> RuleChecks | None:
    """What the rule's picture checks: turned, moved, and the feature function (free
    features changed, or pieces sharing another feature); None when nothing."""
    spec = state.spec
    turn = _worth_checking(state, rule, ROTATE, doubt) is not None
    move = _worth_checking(state, rule, TRANSLATE, doubt) is not None
    free = [
        f.name
        for f in spec.piece_features()
        if _worth_checking(state, rule, ("property", f.name), doubt) is not None
    ]
    shared = state.game_belief_rule("property", "shared")
    shares = (
        shared is rule and _worth_checking(state, rule, ("property", "shared"), doubt) is not None
    )
    held = shared.belief("property", "shared") if shared is not None else None
    if rule.carries_features() or (held is not None and believed(held) and held.yes >= 2):
        free = []  # carried from the first rule, or checked with "any shared feature"
    if not (turn or move or free or shares):
        return None
    feature: tuple[Function, ...] = ()
    if shares or free:  # pieces that share another feature differ in every free one
        feature = (WinProperty(feature="shared" if shares else FREE_FEATURES),)
    return turn, move, feature


def _contradicted_move(rule: Rule) -> bool:
    return any(conflicting(v) for k in (ROTATE, TRANSLATE) if (v := rule.belief(*k)))


def _rule_picture(
    state: LearnerState, rule: Rule, doubt: Doubt, checks: RuleChecks | None
) -> Candidate | None:
    if checks is None:
        return None
    turn, move, feature = checks
    if turn and move and _contradicted_move(rule):
        alone = _one_move_picture(state, rule, doubt)
        if alone is not None:
            return alone
    return _picture(state, rule, turn, move, feature)


def _one_move_picture(state: LearnerState, rule: Rule, doubt: Doubt) -> Candidate | None:
    """The picture of "turned" or "moved" alone, whichever is more likely wrong for the
    answers it heard, after one of them heard a "no": its answer is then about that one
    (a single move's picture counts as a word on it, `actions.effects_of`)."""
    turn, move = (
        chance_wrong(prior_of(state, *key), value, doubt.error)
        if (value := rule.belief(*key)) is not None
        else 0.0
        for key in (ROTATE, TRANSLATE)
    )
    return _picture(state, rule, turn >= move, move > turn, ())


def _picture(
    state: LearnerState,
    rule: Rule,
    turn: bool,
    move: bool,
    feature: tuple[Function, ...],
    game: tuple[bool, bool] = (False, False),
) -> Candidate | None:
    """The first place the rule's picture may stand (turned, moved, `feature`), at a place
    no other belief makes the robot recognise; with `game` (longer, the other player's
    piece), the game's picture at that place too."""
    spec = state.spec
    flips = [(rule, k, v) for k in (ROTATE, TRANSLATE) if (v := rule.belief(*k)) is not None]
    without = _cells(recognised_patterns(spec, _flipped(state.rules, flips)))
    if turn:  # a turn must show a new shape, not the same line elsewhere (180 degrees)
        moved = closure(rule.base, Moves(translate_all=True), spec.rows, spec.cols)
        without |= {m.cells for m in moved}
    tried = 0
    for functions, placed in _places(state, rule, turn, move):
        if (functions and placed.cells in without) or not functions + feature:
            continue
        if any(game):
            check = _longer_and_other(state, rule, *game, head=functions + feature)
        else:
            check = _ask(state, rule, functions + feature)
        tried += 1
        if check is not None or tried >= PLACES:
            return check
    return None


def _game_checks(state: LearnerState, doubt: Doubt) -> tuple[bool, bool]:
    """What the game's picture checks: "a longer line wins too", "their pieces change
    nothing"."""
    longer = state.game_belief_rule(*LONGER)
    other = state.game_belief_rule(*OTHER_PLAYER)
    asks_longer = longer is not None and _worth_checking(state, longer, LONGER, doubt)
    asks_other = other is not None and _worth_checking(state, other, OTHER_PLAYER, doubt)
    return bool(asks_longer), bool(asks_other)


def _game_picture(state: LearnerState, rule: Rule, doubt: Doubt) -> Candidate | None:
    asks_longer, asks_other = _game_checks(state, doubt)
    if not (asks_longer or asks_other):
        return None
    return _longer_and_other(state, rule, asks_longer, asks_other)


#: The functions of a rule's picture and of the game's: a picture with both is grouped.
RULE_FUNCTIONS = ("Translate(offset", "Rotate(angle")
GAME_FUNCTIONS = ("WinProperty(longer)", "AddPiece(")


def is_grouped(formal: str) -> bool:
    """Whether a picture (as `act.formal()` writes it) is a grouped one: the rule's
    placed pattern and the game's longer line or other player's piece in one board."""
    return (
        formal.endswith("WinValue=True)")
        and any(f in formal for f in RULE_FUNCTIONS)
        and any(f in formal for f in GAME_FUNCTIONS)
    )


def _grouped_picture(
    state: LearnerState, rule: Rule, doubt: Doubt, checks: RuleChecks | None
) -> Candidate | None:
    """The rule's picture and the game's as one board, while every belief they check is
    likely right (`Doubt.group_below`): group testing. A "yes" settles them all in one
    turn; a "no" says only that one of them is wrong, so it changes no belief
    (`manager`) and the two pictures follow one by one, as `best` shows them. Once per
    rule. Not with a feature function, whose board the longer line would replace
    (`denotation._pictured`)."""
    if doubt.group_below <= 0.0 or checks is None:
        return None
    turn, move, feature = checks
    if feature or (turn and move and _contradicted_move(rule)):
        return None
    if any(r == rule.id and is_grouped(formal) for r, formal in state.asked):
        return None
    game = _game_checks(state, doubt)
    if not any(game):
        return None
    checked = [(rule, k) for k, asked in ((ROTATE, turn), (TRANSLATE, move)) if asked]
    for asked, key in zip(game, (LONGER, OTHER_PLAYER), strict=True):
        holder = state.game_belief_rule(*key)
        if asked and holder is not None:
            checked.append((holder, key))
    right = 1.0  # the chance that every belief the picture checks is right
    for holder, key in checked:
        if (value := holder.belief(*key)) is not None:
            right *= 1 - chance_wrong(prior_of(state, *key), value, doubt.error)
    if 1 - right >= doubt.group_below:
        return None
    return _picture(state, rule, turn, move, feature, game)


def _known_again(state: LearnerState, rule: Rule) -> bool:
    """The teacher showed a win the earlier rules already recognise, but for the cells
    that must not hold a piece: the robot's own conditions are too narrow ("a longer line
    is no win", "their pieces spoil it"), or the teacher would not have shown it."""
    if rule.id == 1:
        return False
    earlier = recognised_patterns(state.spec, state.rules[: rule.id - 1])
    shown = tuple(sorted(rule.base.pieces))
    return any(
        tuple(q for q in p if not q[1].startswith("~")) == shown and len(p) > len(shown)
        for p in earlier
    )


def _doubt_conditions(state: LearnerState, rule: Rule) -> Candidate | None:
    """After a win shown again: a picture of what the narrow conditions deny."""
    longer = game_belief(state.rules, ("property", "longer"))
    other = game_belief(state.rules, ("other_player", "no_effect"))
    asks_longer = longer is not None and denied(longer)
    asks_other = other is not None and denied(other)
    if not (asks_longer or asks_other) or not _known_again(state, rule):
        return None
    return _longer_and_other(state, rule, asks_longer, asks_other)


def _longer_and_other(
    state: LearnerState,
    rule: Rule,
    asks_longer: bool,
    asks_other: bool,
    head: tuple[Function, ...] = (),
) -> Candidate | None:
    """The game's picture, after `head` (the rule's own functions when grouped)."""
    head = (*head, *((WinProperty(feature="longer"),) if asks_longer else ()))
    for cell in range(state.spec.cells) if asks_other else [None]:
        functions = head if cell is None else (*head, AddPiece(position=cell))
        check = _ask(state, rule, functions)
        if check is not None:
            return check
    return None


def _own_pictures(state: LearnerState, rule: Rule, doubt: Doubt) -> Iterator[Candidate | None]:
    """The beliefs with a picture of their own: "one fewer wins too", "any shared
    feature", "the other value wins too", "flipped over wins too". A game's belief is
    shown on the rule that holds it, so that every answer about it counts on the one
    belief (asked on the current rule, a "no" there would outweigh two yeses on an
    earlier one)."""
    quantity = state.game_belief_rule("property", "quantity")
    if quantity is not None and _worth_checking(state, quantity, ("property", "quantity"), doubt):
        yield _ask(state, quantity, (RemovePiece(position=min(quantity.base.cells)),))
    shared = state.game_belief_rule("property", "shared")
    if shared is not None and _worth_checking(state, shared, ("property", "shared"), doubt):
        yield _ask(state, shared, (WinProperty(feature="shared"),))
    for f in state.spec.piece_features():
        if _worth_checking(state, rule, ("property", f"{f.name}:either"), doubt):
            yield _ask(state, rule, (ReplacePieces(feature=f.name),))
    for kind in kinds():  # a kind's own picture: the rule flipped over
        if kind.picture is not None and _worth_checking(
            state, rule, (kind.component, "All"), doubt
        ):
            yield _ask(state, rule, (kind.picture,))


def verification(state: LearnerState, doubt: Doubt = Doubt()) -> Candidate | None:
    """The next picture worth showing before the robot leaves the current rule, or None
    (`doubt`: `best`'s constants unless a policy knows better)."""
    rule = state.current_rule
    if rule is None:
        return None
    again = _doubt_conditions(state, rule)
    if again is not None:
        return again
    checks = _rule_checks(state, rule, doubt)  # the grouped picture's and the rule's own
    return (
        _grouped_picture(state, rule, doubt, checks)
        or _rule_picture(state, rule, doubt, checks)
        or _game_picture(state, rule, doubt)
        or next((c for c in _own_pictures(state, rule, doubt) if c is not None), None)
    )


def checks_several(act: RobotAct, effects: tuple[Effect, ...]) -> bool:
    """Whether an answer is a verification picture's about more than one belief (the
    visual policy's single boards are not pictures: their answer is about one shift)."""
    if not isinstance(act, RequestInfo) or not act.visual or len(effects) < 2:
        return False
    return pictures(act)


def outvoted(
    state: LearnerState, key: BeliefKey, before: BeliefValue, after: BeliefValue
) -> BeliefValue:
    """A belief after a picture of several beliefs disagreed. Where the words heard on it
    are now in doubt (`actions.doubtful`: it was heard once), it is turned as the picture
    says until its verbal question is asked again (so that question's boards do not take
    it for granted). Where two agreeing answers still outvote the picture (which does not
    say which of its beliefs is wrong), the answer is counted and the belief kept."""
    if doubtful(state, key, after):
        return after
    return BeliefValue(p=before.p, confidence=before.confidence, yes=after.yes, no=after.no)


def _shown_but_features(state: LearnerState, rule: Rule) -> Rule | None:
    """The earlier rule whose moves cover the cells of the demonstration just made (the
    new rule has heard nothing yet): only its features kept it from being recognised."""
    spec = state.spec
    if rule.id == 1 or not spec.piece_features() or spec.owner_feature is not None:
        return None
    if any(key[0] != "coordinate" for key in rule.beliefs):
        return None
    for earlier in state.rules[: rule.id - 1]:
        if rule.base.cells in {m.cells for m in earlier.members(spec)}:
            return earlier
    return None


def revisit(state: LearnerState) -> Candidate | None:
    """Right after a demonstration recognised but for its features: a picture of what
    the earlier rule's narrowing feature beliefs deny ("any shared feature", denied or
    never asked; "the other value wins too"), before the new rule asks its own."""
    rule = state.current_rule
    earlier = _shown_but_features(state, rule) if rule is not None else None
    if earlier is None:
        return None
    checks: list[tuple[Rule, Function]] = []
    if not believed(game_belief(state.rules, ("property", "shared"))):
        holder = state.game_belief_rule("property", "shared") or earlier
        checks.append((holder, WinProperty(feature="shared")))
    for f in state.spec.piece_features():
        if believed(earlier.belief("property", f.name)) and denied(
            earlier.belief("property", f"{f.name}:either")
        ):
            checks.append((earlier, ReplacePieces(feature=f.name)))
    found = next((c for r, f in checks if (c := _ask(state, r, (f,))) is not None), None)
    return found or _carry_instead(state, earlier)


def _carry_instead(state: LearnerState, earlier: Rule) -> Candidate | None:
    """A later rule that asked its features itself may have heard them wrong where the
    first rule did not: "do the features count here as in my first way to win?"."""
    if earlier.id == 1 or earlier.carries_features():
        return None
    act = RequestInfo(
        player=earlier.player, rule=earlier.id, functions=(WinProperty(feature="as_before"),)
    )
    if (earlier.id, act.formal()) in state.asked:
        return None
    return Candidate(act, "property", effects_of(state, act))
