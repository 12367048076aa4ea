"""The robot's move in a recorded game, as a pure function of the learner's state.

A game in the learner's stream (`LearnerState.game_in_play`) holds its depth, its seed, its
index and the moves so far; the robot's knowledge does not change during a game (a lesson
is learned after it ends). So its next move follows from the state alone, which is what
lets `showme replay` check the robot's recorded moves like the questions of a dialog, and
what makes a game taken up after a crash go on as it would have.
"""

from __future__ import annotations

from showme.schema.board import Board
from showme.schema.events import GameStarted, MovePlayed
from showme.service.knowledge.draws import SeededDraws
from showme.service.knowledge.learner import GameInPlay, LearnerState
from showme.service.play.learned import learned_predicate
from showme.service.play.position import NO_PIECE, Move, MoveRules, Position
from showme.service.play.search import Search, TimeUp


def move_chooser(by: str, seed: int, index: int, ply: int) -> SeededDraws:
    """The draws that break ties for `by` ("robot" or "opponent") at one ply of one game."""
    return SeededDraws("play", by, seed, index, ply)


def move_of(rules: MoveRules, played: MovePlayed) -> Move:
    def index(code: str | None) -> int:
        return NO_PIECE if code is None else rules.pieces.index(code)

    return played.cell, index(played.piece), index(played.give)


def position_of(rules: MoveRules, game: GameInPlay) -> Position:
    pos = rules.initial()
    for played in game.moves:
        pos = rules.play(pos, move_of(rules, played))
    return pos


def next_game(state: LearnerState, opponent: str, depth: int, seed: int) -> GameStarted:
    """The learner's next game: named by its count, the robot moving first in even ones."""
    index = state.games_played
    return GameStarted(
        session_id=f"{state.learner}.game-{index + 1}",
        game=state.game,
        index=index,
        robot_player=MoveRules(state.spec).player_ids[index % 2],
        opponent=opponent,
        depth=depth,
        seed=seed,
    )


def board_of(rules: MoveRules, pos: Position) -> Board:
    """The position as a board (what a teacher is shown, what a lesson records)."""
    cells = tuple(tuple(rules.pieces[p] for p in stack) for stack in pos.stacks)
    return Board(rows=rules.spec.rows, cols=rules.spec.cols, cells=cells)


def robot_move(state: LearnerState, depth: int | None = None) -> Move:
    """The move the robot makes next in its game in play, searched `depth` plies deep
    (None: the game's depth; a move recorded with a depth was cut short by time)."""
    return robot_move_within(state, None, depth)[0]


def robot_move_within(
    state: LearnerState, time_up: TimeUp | None, depth: int | None = None
) -> tuple[Move, int | None]:
    """The robot's next move, and the depth it saw when `time_up` stopped the search
    before the game's depth (None when it saw all of it)."""
    game = state.game_in_play
    if game is None:
        raise ValueError("the learner has no game in play")
    rules = MoveRules(state.spec)
    pos = position_of(rules, game)
    search = Search(rules, learned_predicate(state, rules), depth or game.depth)
    move = search.choose(pos, move_chooser("robot", game.seed, game.index, pos.ply), time_up)
    return move, search.stats.depth if search.stats.cut else None
