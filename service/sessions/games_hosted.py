"""Games against the robot hosted by the session engine: dialogd over Zenoh, or the same
engine in this process (`showme play --opponent terminal`).

A game is events in the learner's stream, as every recorded game is (`GameStarted`, one
`MovePlayed` per move, `GameEnded`). The robot's moves come from its learned player
(`service/play/decide.robot_move`, a pure function of the learner's state); the teacher's
moves and verdicts come as wire messages (`PlayMove`, `JudgeClaim`), checked against the
game's a-priori move rules before anything is written.

Learning from play with a person: whenever the robot's predicate says the move just made
won (the robot's own, or the teacher's), the robot says so and the teacher confirms or
denies; when the teacher says they won and the robot did not see it, the robot asks them
to confirm. A teacher who says they won without naming the cells is asked to confirm the
robot's cells when it sees a line there, and refused (`bad_answer`: name them) when it
does not, so a person types the cells only for a win the robot did not see. A move that
waits for a verdict is not committed until the verdict comes, with it: the robot's is
recomputed after a restart (it is a function of the state), the teacher's is held in
memory and asked for again if dialogd restarted meanwhile. The first
denied claim, or a confirmed win the robot did not see, is the game's lesson
(`GameEnded.lesson`), which a session of the `play` policy takes up.
"""

from __future__ import annotations

import weakref
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Literal, Protocol

from pydantic import BaseModel

from showme.schema.events import Event, GameEnded, Lesson, MovePlayed
from showme.schema.game import UnknownGameError
from showme.schema.game_file import GameFileError
from showme.schema.notation import format_board
from showme.schema.wire import (
    CommittedEvent,
    ErrorReply,
    GameView,
    GameWaits,
    GetGame,
    JudgeClaim,
    PlayMove,
    StartGame,
)
from showme.service.knowledge.learner import GameInPlay, LearnerState
from showme.service.play.decide import (
    board_of,
    move_of,
    next_game,
    position_of,
    robot_move_within,
)
from showme.service.play.learned import learned_predicate
from showme.service.play.position import NO_PIECE, Move, MoveRules, Position
from showme.service.sessions.checks import game_refusal, legal_move, line_problem
from showme.service.sessions.learners import commit, load_learner

if TYPE_CHECKING:
    from showme.service.sessions.engine import SessionEngine


class RobotMoves(Protocol):
    """Where the robot's next move is searched: here and now (`InlineMoves`), or away
    from the command path (dialogd's searches, `service/daemon/searches.py`)."""

    def move(self, state: LearnerState) -> tuple[Move, int | None] | None:
        """The robot's move in `state` and the depth it saw when time cut it short; None
        while it is being searched (the command is taken up again when it is found)."""
        ...


class InlineMoves:
    """The search in the caller's thread, to the game's full depth."""

    def move(self, state: LearnerState) -> tuple[Move, int | None]:
        return robot_move_within(state, None)


class SearchPending(Exception):
    """The robot's move is being searched: nothing more was done. `rerun`: nothing was
    committed for the command either, so it is applied again once the move is found;
    otherwise the game is read again (`GetGame`), as it stands after what was committed."""

    def __init__(self, learner: str, rerun: bool) -> None:
        super().__init__(f"the robot is choosing its move for {learner!r}")
        self.learner, self.rerun = learner, rerun


@dataclass(frozen=True)
class _Held:
    """The teacher's move that waits for their verdict (committed with it)."""

    move: MovePlayed
    cells: tuple[int, ...]
    robot_saw: bool
    said_won: bool
    """The teacher said the move won (and left the cells to the robot, which saw a line)."""


@dataclass(frozen=True)
class _InPlay:
    state: LearnerState
    game: GameInPlay
    rules: MoveRules
    pos: Position


def _cells(cells: Sequence[int]) -> str:
    return " ".join(str(c) for c in cells)


class HostedGames:
    def __init__(self, engine: SessionEngine, moves: RobotMoves | None = None) -> None:
        # The engine holds its hosted games; they hold it back weakly, so that an engine
        # nobody holds any more (one per in-process session: eval, replay, benches) is
        # freed at once with its store and events, not left to the cycle collector.
        self._engine = weakref.ref(engine)
        self.held: dict[str, _Held] = {}
        self.moves = moves or InlineMoves()
        self._found: dict[str, tuple[int, Move, int | None]] = {}
        """Per learner, the robot's move found at a stream version: asked for its verdict
        and then played, it is searched once."""
        self._began: dict[str, int] = {}
        """Per learner, the stream version the command being applied began at."""

    @property
    def engine(self) -> SessionEngine:
        engine = self._engine()
        if engine is None:
            raise RuntimeError("the session engine of these hosted games is gone")
        return engine

    def handlers(self) -> dict[type[Any], Callable[[Any, str], BaseModel]]:
        return {
            StartGame: self.start,
            GetGame: self.get,
            PlayMove: self.move,
            JudgeClaim: self.judge,
        }

    # --- commands -----------------------------------------------------------------------

    def _state(self, learner: str, caller: str) -> LearnerState | ErrorReply:
        """The learner's state, or why `caller` may not play with it now."""
        engine = self.engine
        refusal = game_refusal(learner)
        if refusal is not None:
            return refusal
        owner = engine.owner_of(learner)
        if owner and owner != caller:
            return ErrorReply(code="forbidden", message=f"learner {learner!r} is not {caller}'s")
        if engine.held_elsewhere(learner):
            return ErrorReply(code="conflict", message=f"learner {learner!r} is busy elsewhere")
        state = load_learner(engine.store, learner)
        self._began[learner] = state.version
        if not state.game:
            return ErrorReply(code="no_game", message=f"no learner {learner!r}: teach it first")
        if state.status == "running":
            message = f"learner {learner!r} is in session {state.session_id}: pause it first"
            return ErrorReply(code="conflict", message=message)
        return state

    def start(self, m: StartGame, caller: str) -> BaseModel:
        state = self._state(m.learner, caller)
        if isinstance(state, ErrorReply):
            return state
        try:
            game = self.engine.games.resolve(m.game)  # a name, as dialogd takes games
        except (UnknownGameError, GameFileError) as error:
            return ErrorReply(code="unknown_game", message=str(error))
        if state.game != game:
            message = f"learner {m.learner!r} learned {state.game}, not {m.game}"
            return ErrorReply(code="learner_mismatch", message=message)
        if len(m.opponent) > 64:
            return ErrorReply(code="bad_name", message="opponents are at most 64 characters")
        if state.game_in_play is None:
            started = next_game(state, m.opponent, m.depth, m.seed)
            state = self._commit(state, [started])
        return self._advance(state)

    def _in_play(self, learner: str, caller: str) -> _InPlay | ErrorReply:
        """The learner's game in play as it stands, or why there is none to act on."""
        state = self._state(learner, caller)
        if isinstance(state, ErrorReply):
            return state
        game = state.game_in_play
        if game is None:
            return ErrorReply(code="no_game", message=f"learner {learner!r} has no game in play")
        rules = MoveRules(state.spec)
        return _InPlay(state, game, rules, position_of(rules, game))

    def get(self, m: GetGame, caller: str) -> BaseModel:
        found = self._in_play(m.learner, caller)
        return found if isinstance(found, ErrorReply) else self._advance(found.state)

    def move(self, m: PlayMove, caller: str) -> BaseModel:
        found = self._in_play(m.learner, caller)
        if isinstance(found, ErrorReply):
            return found
        state, game, rules, pos = found.state, found.game, found.rules, found.pos
        if pos.to_move == game.robot_player or m.ply != pos.ply or m.learner in self.held:
            return self._out_of_turn(state, m.ply)
        move = legal_move(rules, rules.moves(pos), m)
        if isinstance(move, ErrorReply):
            return move
        after = rules.play(pos, move)
        seen = learned_predicate(state, rules).completed_cells(after, pos.to_move, move[0])
        played = _played(rules, game, pos.ply, pos.to_move, "opponent", move)
        if seen is not None and m.won and m.cells:  # both name the line: the win is agreed
            return self._end(state, [played.model_copy(update={"claim": True})], "opponent")
        if seen is None and not m.won:
            return self._advance(self._commit(state, [played]))
        if seen is None:
            problem = line_problem(rules, after, pos.to_move, m.cells)
            if problem:
                return ErrorReply(code="bad_answer", message=problem)
        cells = seen or tuple(sorted(m.cells))
        self.held[m.learner] = _Held(played, cells, seen is not None, m.won)
        return self._advance(state)

    def judge(self, m: JudgeClaim, caller: str) -> BaseModel:
        found = self._in_play(m.learner, caller)
        if isinstance(found, ErrorReply):
            return found
        state, game, pos = found.state, found.game, found.pos
        if m.ply != pos.ply:
            return self._out_of_turn(state, m.ply)
        if pos.to_move == game.robot_player:
            claim = self._robot_claim(state, game)
            if claim is None:
                return self._out_of_turn(state, m.ply)
            played = claim[0].model_copy(update={"claim": m.verdict})
            if m.verdict:
                return self._end(state, [played], "robot")
            return self._advance(self._commit(state, [played]))
        held = self.held.pop(m.learner, None)
        if held is None or held.move.ply != pos.ply:
            return self._out_of_turn(state, m.ply)
        played = held.move.model_copy(update={"claim": m.verdict if held.robot_saw else None})
        if not m.verdict:
            return self._advance(self._commit(state, [played]))
        unseen = None if held.robot_saw else held.cells
        return self._end(state, [played], "opponent", unseen)

    # --- the game going on ----------------------------------------------------------------

    def _commit(self, state: LearnerState, events: Sequence[Event]) -> LearnerState:
        engine = self.engine
        owner = engine.owner_of(state.learner)
        after = commit(engine.store, state.learner, state, events)
        for i, event in enumerate(events, 1):
            engine.publisher.committed(
                owner,
                CommittedEvent(
                    learner=state.learner,
                    session_id=event.session_id,
                    stream_version=state.version + i,
                    event=event,
                ),
            )
        return after

    def _robot_claim(
        self, state: LearnerState, game: GameInPlay
    ) -> tuple[MovePlayed, tuple[int, ...] | None] | None:
        """The robot's next move and the cells its predicate says it wins with; None when
        the robot is not to move or has no move."""
        rules = MoveRules(state.spec)
        pos = position_of(rules, game)
        if pos.to_move != game.robot_player or not rules.moves(pos):
            return None
        move, depth = self._robot_move(state)
        after = rules.play(pos, move)
        cells = learned_predicate(state, rules).completed_cells(after, pos.to_move, move[0])
        played = _played(rules, game, pos.ply, pos.to_move, "robot", move)
        return played.model_copy(update={"depth": depth}) if depth else played, cells

    def _robot_move(self, state: LearnerState) -> tuple[Move, int | None]:
        found = self._found.get(state.learner)
        if found is not None and found[0] == state.version:
            return found[1], found[2]
        searched = self.moves.move(state)
        if searched is None:
            rerun = self._began.get(state.learner) == state.version
            raise SearchPending(state.learner, rerun)
        self._found[state.learner] = (state.version, *searched)
        return searched

    def _advance(self, state: LearnerState) -> GameView:
        """Play the robot's moves until the teacher is asked something, or the game ends."""
        while True:
            game = state.game_in_play
            assert game is not None
            rules = MoveRules(state.spec)
            pos = position_of(rules, game)
            if not rules.moves(pos):
                return self._end(state, [], "draw")
            if pos.to_move != game.robot_player:
                held = self.held.get(state.learner)
                if held is None or held.move.ply != pos.ply:
                    self.held.pop(state.learner, None)
                    return _view(state, "move")
                if held.robot_saw and held.said_won:
                    question = (
                        f"You say you won: the robot sees your line on cells {_cells(held.cells)}."
                        " Is that it?"
                    )
                elif held.robot_saw:
                    question = (
                        f"The robot sees a line of yours on cells {_cells(held.cells)}: "
                        "have you won?"
                    )
                else:
                    question = (
                        f"The robot does not see a win on cells {_cells(held.cells)}: "
                        "have you really won?"
                    )
                return _view(state, "verdict", held.move, held.cells, question)
            claim = self._robot_claim(state, game)
            assert claim is not None
            played, cells = claim
            if cells is not None:
                question = f"The robot says it has won with cells {_cells(cells)}: has it?"
                return _view(state, "verdict", played, cells, question)
            state = self._commit(state, [played])

    def _end(
        self,
        state: LearnerState,
        moves: list[MovePlayed],
        result: Literal["robot", "opponent", "draw"],
        unseen: tuple[int, ...] | None = None,
    ) -> GameView:
        game = state.game_in_play
        assert game is not None
        lesson = _lesson(state, (*game.moves, *moves), unseen)
        reasons = {
            "robot": "the robot made a line",
            "opponent": "the opponent made a line" + (" the robot did not see" if unseen else ""),
            "draw": "no move left",
        }
        ended = GameEnded(
            session_id=game.game_id,
            result=result,
            reason=reasons[result],
            lesson=lesson,
        )
        self.held.pop(state.learner, None)
        self._found.pop(state.learner, None)
        self._commit(state, [*moves, ended])
        return _view(state, "over").model_copy(
            update={
                "moves": (*game.moves, *moves),
                "ply": len(game.moves) + len(moves),
                "result": result,
                "reason": ended.reason,
                "lesson": lesson,
            }
        )

    def _out_of_turn(self, state: LearnerState, ply: int) -> ErrorReply:
        view = self._advance(state)
        wanted = "your move" if view.waiting == "move" else "a verdict on: " + view.question
        return ErrorReply(
            code="out_of_turn", message=f"not now (ply {ply}): the game waits for {wanted}"
        )


def _played(
    rules: MoveRules,
    game: GameInPlay,
    ply: int,
    player: int,
    by: Literal["robot", "opponent"],
    move: Move,
) -> MovePlayed:
    cell, piece, give = move
    return MovePlayed(
        session_id=game.game_id,
        ply=ply,
        player=player,
        by=by,
        cell=cell,
        piece=None if piece == NO_PIECE else rules.pieces[piece],
        give=None if give == NO_PIECE else rules.pieces[give],
    )


def _lesson(
    state: LearnerState, moves: Sequence[MovePlayed], unseen: tuple[int, ...] | None
) -> Lesson | None:
    """The game's lesson: its first denied claim, else the unseen win it ended with."""
    rules = MoveRules(state.spec)
    predicate = learned_predicate(state, rules)
    pos = rules.initial()
    for played in moves:
        pos = rules.play(pos, move_of(rules, played))
        if played.claim is False:
            cells = predicate.completed_cells(pos, played.player, played.cell) or ()
            board = format_board(state.spec, board_of(rules, pos))
            return Lesson(kind="denied_claim", cells=cells, player=played.player, board=board)
    if unseen is None or not moves:
        return None
    board = format_board(state.spec, board_of(rules, pos))
    return Lesson(kind="unseen_loss", cells=unseen, player=moves[-1].player, board=board)


def _view(
    state: LearnerState,
    waiting: GameWaits,
    pending: MovePlayed | None = None,
    cells: tuple[int, ...] = (),
    question: str = "",
) -> GameView:
    game = state.game_in_play
    assert game is not None
    return GameView(
        learner=state.learner,
        game_id=game.game_id,
        game=state.game,
        index=game.index,
        robot_player=game.robot_player,
        depth=game.depth,
        moves=game.moves,
        ply=len(game.moves),
        waiting=waiting,
        pending=pending,
        claim_cells=cells,
        question=question,
    )
