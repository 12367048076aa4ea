"""What a question is about: the set of concrete boards it denotes and the claim it makes.

Every question is answered by judging boards, so the same teacher works for every game and
a person can be shown exactly what is being asked. Each function's part is its kind's
(`service/kinds/`): here the kinds are put together as Table 5 joins functions, the
ShiftBoard ones moving the pattern and the ChangeDisk ones changing its boards. Every
board is physically valid for its game (`realize`, `variations`).
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from functools import lru_cache

from showme.schema.acts import Claim, RequestInfo, RequestOtherPlayer, RobotAct
from showme.schema.functions import Function
from showme.schema.game import GameSpec, game_spec
from showme.service.kinds.registry import kind_of
from showme.service.knowledge.extension import Moves, closure
from showme.service.knowledge.geometry import Pattern, Placement
from showme.service.knowledge.learner import LearnerState
from showme.service.knowledge.realize import realize
from showme.service.knowledge.rules import Rule, carried_features, rule_features
from showme.service.knowledge.variations import Denotation, additions, boards_of

NO_MOVES = Moves()


def shifted_patterns(
    spec: GameSpec, base: Pattern, shifts: Sequence[Function], held: Moves = NO_MOVES
) -> list[Pattern]:
    """The closure for `All` functions (base included), together with the moves the rule
    already holds (`held`): exactly what a yes would make it recognise, so a turn asked
    about a square near the edge also shows the squares it would turn elsewhere. One
    moved pattern for a concrete function."""
    return list(each_shifted(spec, base, shifts, held))


def each_shifted(
    spec: GameSpec, base: Pattern, shifts: Sequence[Function], held: Moves = NO_MOVES
) -> Iterator[Pattern]:
    """`shifted_patterns` one at a time, in order: a search for the first board of a
    question (`showing`) reads two or three of a closure of dozens."""
    moves = NO_MOVES
    for f in shifts:
        kind = kind_of(f)
        if kind.concrete(f):
            moved = kind.place(f, base, spec.rows, spec.cols)
            if moved:
                yield moved
            return
        moves = moves.union(kind.moves(f))
    if moves.any():
        moves = moves.union(held)
    members = closure(base, moves, spec.rows, spec.cols)
    yield base
    for member in _by_key(members):
        if member != base:
            yield member


@lru_cache(maxsize=1 << 12)
def _by_key(members: frozenset[Pattern]) -> tuple[Pattern, ...]:
    """A closure's members in the order of what they show; one closure serves every
    translation of a base (`extension.closure`), so it is sorted once for all of them.
    With the base put first, this is the order of (not the base, key), ties as found."""
    return tuple(sorted(members, key=Pattern.key))


def _pictured(
    spec: GameSpec, base: Pattern, free: frozenset[str], player: int, act: RequestInfo
) -> Denotation:
    """A picture that checks several beliefs at once (`verification`): the pattern turned
    and moved as the functions say, with every free feature changed at one piece
    (`WinProperty(free)`), or the line made longer, or the verbal question's first board
    for another property; with `AddPiece(position)`, one of the other player's pieces
    there. One board, claimed to be a win."""
    placed: Pattern | None = base
    for f in act.functions:
        if placed is not None:
            placed = kind_of(f).place(f, placed, spec.rows, spec.cols)
    if placed is None:
        return (), "all"
    adds = [f for f in act.functions if kind_of(f).adds_other_piece]
    spare = 1 if adds else 0
    groups: Sequence[Sequence[Sequence[Placement]]] = [[sorted(placed.pieces)]]
    for f in act.functions:
        instead = kind_of(f).picture_groups(f, spec, placed, free)
        if instead is not None:
            groups = instead
    for group in groups:
        boards = boards_of(spec, group, spare)
        for add in adds:
            boards = [a for b in boards[:1] for a in kind_of(add).added(add, spec, b, player)]
        if boards:
            return (boards[0],), "all"
    return (), "all"


def pictures(act: RequestInfo) -> bool:
    """Whether a visual question is a verification picture (not the visual policy's)."""
    return len(act.functions) > 1 or kind_of(act.functions[0]).pictured


def _request_info(
    spec: GameSpec,
    base: Pattern,
    free: frozenset[str],
    player: int,
    act: RequestInfo,
    held: Moves,
) -> Denotation:
    if act.visual and pictures(act):
        return _pictured(spec, base, free, player, act)
    for f in act.functions:
        own = kind_of(f).own_denotation(f, spec, base, free)
        if own is not None:
            return own
    shifts = [f for f in act.functions if f.family == "shift"]
    patterns = shifted_patterns(spec, base, shifts, held)
    claim: Claim = "all"
    adds = any(kind_of(f).adds_other_piece for f in act.functions)
    boards = boards_of(spec, [sorted(p.pieces) for p in patterns], 1 if adds else 0)
    for f in act.functions:
        boards, claim = kind_of(f).change(f, spec, patterns, boards, claim, player, act.visual)
    return tuple(boards), claim


@lru_cache(maxsize=1 << 14)
def _denote(
    game: str,
    base: Pattern,
    free: frozenset[str],
    player: int,
    act: RequestInfo | RequestOtherPlayer,
    held: Moves = NO_MOVES,
) -> Denotation:
    spec = game_spec(game)
    if isinstance(act, RequestOtherPlayer):
        board = realize(spec, base.pieces, spare=1)
        return tuple(additions(spec, board, player) if board else []), "all"
    return _request_info(spec, base, free, player, act, held)


def free_features_of(state: LearnerState, act: RequestInfo | RequestOtherPlayer) -> frozenset[str]:
    """The features a question about `act.rule` treats as free: the rule's own, or, for
    "as in my first way to win?", what the first rule's features say is free here."""
    rule = state.rule(act.rule)
    asks_transfer = isinstance(act, RequestInfo) and any(
        kind_of(f).carries_features(f) for f in act.functions
    )
    free, _ = (
        carried_features(state.spec, state.rules, rule)
        if asks_transfer
        else rule_features(state.spec, state.rules, rule)
    )
    return free


def held_moves(rule: Rule, act: RequestInfo) -> Moves:
    """The moves of `rule` a question takes for granted besides its own `All` shifts
    (`Rule.assumed_moves`: only those heard before the shifts it asks about)."""
    asked = [kind_of(f).key(f) for f in act.functions if kind_of(f).asks_all(f)]
    return rule.assumed_moves(asked)


def denote(state: LearnerState, act: RobotAct) -> Denotation:
    """The boards and claim of a question; a pure function of the rule it is about, cached."""
    if isinstance(act, RequestOtherPlayer | RequestInfo):
        rule = state.rule(act.rule)
        free = free_features_of(state, act)
        held = held_moves(rule, act) if isinstance(act, RequestInfo) else NO_MOVES
        return _denote(state.game, rule.base, free, rule.player, act, held)
    return (), "all"
