"""The learner: a robot's knowledge of one game, as the fold of its events.

`evolve(state, event)` is the one place state changes; `replay(events)` folds it. A
learner outlives its sessions: a new session starts from every rule and belief before.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field, fields, replace
from typing import Any

from showme.schema.acts import Finish, Negate, RequestNewWinCondition
from showme.schema.events import (
    BeliefUpdated,
    DemonstrationObserved,
    Event,
    GameEnded,
    GameStarted,
    Lesson,
    MovePlayed,
    RuleInitialized,
    SessionFinished,
    SessionPaused,
    SessionResumed,
    SessionStarted,
    TurnExchanged,
)
from showme.schema.game import GameSpec, game_spec
from showme.service.knowledge.beliefs import believed, denied, resolved
from showme.service.knowledge.geometry import Pattern
from showme.service.knowledge.rules import Recognised, Rule, recognised_patterns


@dataclass(frozen=True)
class GameInPlay:
    """A game started and not yet ended: enough to take it up at its last committed move."""

    game_id: str
    index: int
    robot_player: int
    opponent: str
    depth: int
    seed: int
    moves: tuple[MovePlayed, ...] = ()


@dataclass(frozen=True)
class LearnerState:
    learner: str = ""
    owner: str = ""
    """The identity the learner belongs to: whoever started its first session."""
    game: str = ""
    session_id: str | None = None
    policy: str = ""
    seed: int = 0
    params: Mapping[str, Any] = field(default_factory=dict)
    rules: tuple[Rule, ...] = ()
    turn: int = 0
    sessions: int = 0
    asked: frozenset[tuple[int, str]] = frozenset()
    no_more_rules: bool = False
    #: The teacher said there is no other way to win once, but has contradicted
    #: themselves before: the robot asks once more before it believes it.
    doubted_no_more: bool = False
    status: str = "new"
    paused_by: str | None = None
    """Who must come back for a paused session to go on (the `cause` of its pause)."""
    games_played: int = 0
    game_in_play: GameInPlay | None = None
    lesson: Lesson | None = None
    """What the last game taught that no learning turn has taken up yet."""
    version: int = 0

    @property
    def spec(self) -> GameSpec:
        return game_spec(self.game)

    @property
    def p_u(self) -> float:
        return float(self.params.get("p_u", 1.0))

    def rule(self, rule_id: int) -> Rule:
        return self.rules[rule_id - 1]

    @property
    def current_rule(self) -> Rule | None:
        return self.rules[-1] if self.rules else None

    def game_resolved(self, component: str, position: str) -> bool:
        return any(resolved(r.belief(component, position)) for r in self.rules)

    def game_belief_rule(self, component: str, position: str) -> Rule | None:
        """The latest rule that has heard about a game-level component."""
        for rule in reversed(self.rules):
            if rule.belief(component, position) is not None:
                return rule
        return None

    def recognised(self) -> frozenset[Recognised]:
        return recognised_patterns(self.spec, self.rules)


def _next(state: LearnerState, **changes: Any) -> LearnerState:
    """`dataclasses.replace` for the one class folded thousands of times a second: a state
    holds its fields and nothing else (no `__post_init__`, nothing cached on it), so the
    copy of its fields with `changes` over them is the new state, without `replace`'s
    checks and twenty frozen `__setattr__` calls."""
    if not _STATE_FIELDS.issuperset(changes):  # no set built on the way, as `-` would
        unknown = changes.keys() - _STATE_FIELDS
        raise TypeError(f"LearnerState has no field {', '.join(sorted(unknown))}")
    new = object.__new__(LearnerState)
    new.__dict__.update(state.__dict__)
    new.__dict__.update(changes)
    return new


_STATE_FIELDS = frozenset(f.name for f in fields(LearnerState))
assert not hasattr(LearnerState, "__post_init__"), "a state would skip it: see _next"


def _started(state: LearnerState, event: SessionStarted, version: int) -> LearnerState:
    return _next(
        state,
        learner=event.learner,
        owner=state.owner or event.owner,
        game=event.game,
        session_id=event.session_id,
        policy=event.policy,
        seed=event.seed,
        params=dict(event.params),
        turn=0,
        sessions=state.sessions + 1,
        status="running",
        paused_by=None,
        version=version,
    )


def _exchanged(state: LearnerState, event: TurnExchanged, version: int) -> LearnerState:
    act = event.agent.act
    asked = state.asked
    rule = getattr(act, "rule", None)
    if rule is not None:
        asked = asked | {(rule, act.formal())}
    no_more, doubted = state.no_more_rules, state.doubted_no_more
    if isinstance(act, RequestNewWinCondition) and isinstance(event.teacher.act, Negate):
        no_more, doubted = _heard_no_more(state)
    status = "finished" if isinstance(act, Finish) else state.status
    return _next(
        state,
        turn=event.turn + 1,
        asked=asked,
        no_more_rules=no_more,
        doubted_no_more=doubted,
        status=status,
        version=version,
    )


def _heard_no_more(state: LearnerState) -> tuple[bool, bool]:
    """(no more rules, doubted) after "there is no other way to win". With no rule at all
    it cannot be true (every game has a win); from a teacher who has contradicted
    themselves, or while a rule's line may neither move nor turn (a game of separate ways
    to win, where one wrong "no" would lose all the others), it is believed the second
    time."""
    if not state.rules:
        return False, False
    contradicted = any(v.yes and v.no for r in state.rules for v in r.beliefs.values())
    narrow = any(_narrow(state, r) for r in state.rules)
    if (contradicted or narrow) and not state.doubted_no_more:
        return False, True
    return True, state.doubted_no_more


def _narrow(state: LearnerState, rule: Rule) -> bool:
    """A rule that may neither move nor turn, or whose shared pieces must agree in more
    than one feature: what it does not cover, other rules may (or one wrong answer
    narrowed it), so "no other way to win" is worth hearing twice."""
    if denied(rule.belief("rotate", "All")) or denied(rule.belief("translate", "All")):
        return True
    if state.spec.owner_feature is not None:
        return False
    features = state.spec.piece_features()
    return sum(believed(rule.belief("property", f.name)) for f in features) > 1


def _rule_initialized(state: LearnerState, event: RuleInitialized, version: int) -> LearnerState:
    rule = Rule(
        id=event.rule,
        player=event.player,
        base=Pattern(pivot=event.pivot, pieces=frozenset(event.pattern)),
    )
    # A new way to win shown: whatever "no other way to win" was heard before was wrong,
    # so the next one is not believed on the strength of it.
    return _next(state, rules=(*state.rules, rule), doubted_no_more=False, version=version)


def _belief_updated(state: LearnerState, event: BeliefUpdated, version: int) -> LearnerState:
    rules = list(state.rules)
    index = event.rule - 1
    rules[index] = rules[index].with_belief(event.component, event.position, event.after)
    return _next(state, rules=tuple(rules), version=version)


def _played(
    state: LearnerState, event: GameStarted | MovePlayed | GameEnded, version: int
) -> LearnerState:
    if isinstance(event, GameStarted):
        started = GameInPlay(
            game_id=event.session_id,
            index=event.index,
            robot_player=event.robot_player,
            opponent=event.opponent,
            depth=event.depth,
            seed=event.seed,
        )
        return _next(state, game_in_play=started, version=version)
    game = state.game_in_play
    if game is None or game.game_id != event.session_id:
        raise ValueError(f"{event.type} of game {event.session_id}, which was never started")
    if isinstance(event, MovePlayed):
        moved = replace(game, moves=(*game.moves, event))
        return _next(state, game_in_play=moved, version=version)
    return _next(
        state,
        game_in_play=None,
        games_played=state.games_played + 1,
        lesson=event.lesson or state.lesson,
        version=version,
    )


def evolve(state: LearnerState, event: Event) -> LearnerState:
    version = state.version + 1  # set by the one `replace` of each event: a state is big
    if isinstance(event, SessionStarted):
        return _started(state, event, version)
    if isinstance(event, TurnExchanged):
        return _exchanged(state, event, version)
    if isinstance(event, RuleInitialized):
        return _rule_initialized(state, event, version)
    if isinstance(event, BeliefUpdated):
        return _belief_updated(state, event, version)
    if isinstance(event, SessionPaused):
        return _next(state, status="paused", paused_by=event.cause, version=version)
    if isinstance(event, SessionResumed):
        return _next(
            state, status="running", session_id=event.session_id, paused_by=None, version=version
        )
    if isinstance(event, SessionFinished):
        # A session of the `play` policy is the learning turn that takes a lesson up.
        lesson = None if state.policy == "play" else state.lesson
        return _next(state, status="finished", lesson=lesson, version=version)
    if isinstance(event, GameStarted | MovePlayed | GameEnded):
        return _played(state, event, version)
    if isinstance(event, DemonstrationObserved):
        return _next(state, version=version)
    raise TypeError(f"no fold for event {type(event).__name__}")


def replay(events: Iterable[Event], state: LearnerState | None = None) -> LearnerState:
    state = state or LearnerState()
    for event in events:
        state = evolve(state, event)
    return state
