"""Every belief about a property of the game changes what the robot sees at the board:
quantity (a pattern short of one piece wins), order (built in its order only) and the
other player (its piece where the line would go on spoils the line)."""

from __future__ import annotations

from dataclasses import replace

from showme.clients.evaluation.sessions import run_session
from showme.schema.events import BeliefValue
from showme.service.knowledge.learner import LearnerState
from showme.service.play.learned import learned_predicate
from showme.service.play.position import MoveRules, Position

DENIED = BeliefValue(p=0.0, confidence=1.0, no=1)
BELIEVED = BeliefValue(p=1.0, confidence=1.0, yes=1)


def _with(state: LearnerState, component: str, position: str, value: BeliefValue) -> LearnerState:
    rule = state.game_belief_rule(component, position)
    assert rule is not None
    rules = list(state.rules)
    rules[rule.id - 1] = rule.with_belief(component, position, value)
    return replace(state, rules=tuple(rules))


def _play(rules: MoveRules, cells: list[int], pieces: list[str] | None = None) -> Position:
    """Pieces put on `cells` in this order, the players alternating."""
    pos = rules.initial()
    for index, cell in enumerate(cells):
        code = pieces[index] if pieces else None
        move = next(
            m
            for m in rules.moves(pos)
            if m[0] == cell and (code is None or rules.pieces[m[1]] == code)
        )
        pos = rules.play(pos, move)
    return pos


def test_told_that_quantity_does_not_matter_the_robot_sees_three_as_a_win() -> None:
    full = run_session("connect4", "best", 1).state
    rules = MoveRules(full.spec)
    pos = _play(rules, [0, 7, 1, 8, 2])  # yellow 0, 1, 2 along the bottom; red above
    assert not learned_predicate(full, rules).completed(pos, 1, 2)
    careless = learned_predicate(_with(full, "property", "quantity", DENIED), rules)
    assert careless.completed(pos, 1, 2)
    column = _play(rules, [0, 1, 7, 2, 14])  # yellow 0, 7, 14 up the first column
    assert careless.completed(column, 1, 14)
    assert not learned_predicate(full, rules).completed(column, 1, 14)


def test_told_that_order_matters_the_robot_wins_only_in_the_order_of_the_cells() -> None:
    full = run_session("connect4", "best", 1).state
    rules = MoveRules(full.spec)
    strict = learned_predicate(_with(full, "permute", "any_order", DENIED), rules)
    plain = learned_predicate(full, rules)
    in_order = _play(rules, [0, 7, 1, 8, 2, 9, 3])
    backwards = _play(rules, [3, 10, 2, 9, 1, 8, 0])
    assert plain.completed(in_order, 1, 3) and plain.completed(backwards, 1, 0)
    assert strict.completed(in_order, 1, 3)
    assert not strict.completed(backwards, 1, 0)


def test_told_that_the_other_player_spoils_a_line_the_robot_sees_it_spoilt() -> None:
    full = run_session("connect4", "best", 1).state
    rules = MoveRules(full.spec)
    wary = learned_predicate(_with(full, "other_player", "no_effect", DENIED), rules)
    plain = learned_predicate(full, rules)
    closed = _play(rules, [0, 4, 1, 7, 2, 8, 3])  # yellow 0-3, red at 4 closes the row
    open_row = _play(rules, [0, 7, 1, 8, 2, 9, 3])  # yellow 0-3, red above it
    assert plain.completed(closed, 1, 3) and plain.completed(open_row, 1, 3)
    assert wary.completed(open_row, 1, 3)
    assert not wary.completed(closed, 1, 3)


def test_a_game_in_play_and_a_lesson_survive_a_snapshot() -> None:
    from showme.schema.events import GameEnded, GameStarted, Lesson, MovePlayed
    from showme.service.knowledge.learner import evolve
    from showme.service.knowledge.snapshot import state_from_json, state_to_json

    state = run_session("connect4", "best", 1).state
    lesson = Lesson(kind="unseen_loss", cells=(0, 8, 16, 24), player=2, board="x")
    for event in (
        GameStarted(
            session_id="g1",
            game="connect4",
            index=0,
            robot_player=1,
            opponent="reference",
            depth=4,
            seed=3,
        ),
        MovePlayed(session_id="g1", ply=0, player=1, by="robot", cell=3, piece="Y"),
        GameEnded(session_id="g1", result="opponent", reason="a line", lesson=lesson),
        GameStarted(
            session_id="g2",
            game="connect4",
            index=1,
            robot_player=2,
            opponent="reference",
            depth=4,
            seed=3,
        ),
        MovePlayed(session_id="g2", ply=0, player=1, by="opponent", cell=2, piece="Y"),
    ):
        state = evolve(state, event)
    assert state.games_played == 1 and state.lesson == lesson
    assert state.game_in_play is not None and len(state.game_in_play.moves) == 1
    assert state_from_json(state_to_json(state)) == state
