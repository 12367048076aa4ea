"""Games in the learner's stream, and learning from them.

Each game's start, every move and its end are committed as events of the learner
(`GameStarted`, `MovePlayed`, `GameEnded`) through the same commit the session engine
uses, one move per transaction: a game killed mid-way is taken up at its last committed
move and goes on exactly as it would have (every choice is seeded by the game and the
ply). With learning on, a game that ended with a lesson (a denied claim, an opponent's
win the robot did not see) is followed by one session of the `play` policy, through the
session engine, with the simulated teacher, who saw the game: asked for a way to win, it
shows the line the robot lost to.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from showme.clients.evaluation.measure import knowledge_report
from showme.clients.evaluation.sessions import run_session
from showme.clients.referee.match import MatchResult
from showme.clients.referee.referee import BoardSide, GameRecord, Played, play_game
from showme.clients.simulated.teacher import SimulatedTeacher
from showme.schema.events import Event, GameEnded, MovePlayed
from showme.schema.game import GameSpec
from showme.service.knowledge.learner import LearnerState
from showme.service.play.decide import move_of, next_game
from showme.service.play.learned import learned_predicate
from showme.service.play.players import Player, SearchPlayer
from showme.service.play.position import NO_PIECE, MoveRules
from showme.service.sessions.learners import commit, load_learner
from showme.service.sessions.ports import CountingSessionIds
from showme.service.sessions.writers import LearnerLease
from showme.service.store import EventStore


def _move_played(rules: MoveRules, game_id: str, played: Played) -> MovePlayed:
    cell, piece, give = played.move
    return MovePlayed(
        session_id=game_id,
        ply=played.ply,
        player=played.player,
        by=played.by,
        cell=cell,
        piece=None if piece == NO_PIECE else rules.pieces[piece],
        give=None if give == NO_PIECE else rules.pieces[give],
        claim=played.claim,
        aimed=played.aimed,
    )


@dataclass
class RecordedPlay:
    """The robot (a learner in `store`) against one opponent, game after game."""

    store: EventStore
    learner: str
    spec: GameSpec
    opponent_name: str
    opponent: Player
    depth: int
    seed: int
    learn: bool = False
    board_side: BoardSide | None = None
    #: This process's lease on the learner (a SQL store), renewed before every commit.
    lease: LearnerLease | None = None
    coverage: list[float] = field(default_factory=list)

    def _commit(self, state: LearnerState, events: list[Event]) -> LearnerState:
        if self.lease is not None:
            self.lease.renew()
        return commit(self.store, self.learner, state, events)

    def play(self, games: int, progress: Callable[[], None] | None = None) -> MatchResult:
        """`games` games; a game the stream left unfinished is taken up first and counts."""
        result = MatchResult(game=self.spec.name)
        state = load_learner(self.store, self.learner)
        if self.learn and state.lesson is not None and state.game_in_play is None:
            state = self._learning_turn(state)  # a lesson an interrupted run left behind
        for _ in range(games):
            state, record = self._game(state)
            result.records.append(record)
            if self.learn and state.lesson is not None:
                state = self._learning_turn(state)
            self.coverage.append(knowledge_report(state)["coverage"] if state.rules else 0.0)
            if progress:
                progress()
        return result

    def _game(self, state: LearnerState) -> tuple[LearnerState, GameRecord]:
        rules = MoveRules(self.spec)
        game = state.game_in_play
        if game is None:
            started = next_game(state, self.opponent_name, self.depth, self.seed)
            state = self._commit(state, [started])
            game = state.game_in_play
        assert game is not None
        predicate = learned_predicate(state, rules)
        robot = SearchPlayer.of("robot", rules, predicate, game.depth)
        game_id = game.game_id
        current = state

        def committed(played: Played) -> None:
            nonlocal current
            current = self._commit(current, [_move_played(rules, game_id, played)])

        record = play_game(
            self.spec,
            robot,
            self.opponent,
            robot_first=game.robot_player == rules.player_ids[0],
            robot_predicate=predicate,
            seed=game.seed,
            index=game.index,
            start=[move_of(rules, m) for m in game.moves],
            on_move=committed,
            board_side=self.board_side,
        )
        ended = GameEnded(
            session_id=game_id, result=record.result, reason=record.reason, lesson=record.lesson
        )
        return self._commit(current, [ended]), record

    def _learning_turn(self, state: LearnerState) -> LearnerState:
        lesson = state.lesson
        assert lesson is not None
        prefer = [lesson.cells] if lesson.kind == "unseen_loss" else []
        teacher = SimulatedTeacher(self.spec, seed=self.seed + state.sessions, prefer=prefer)
        ids = CountingSessionIds(prefix=f"{self.learner}.lesson-", count=state.sessions)
        run_session(
            self.spec.name,
            "play",
            self.seed,
            teacher=teacher,
            learner=self.learner,
            store=self.store,
            ids=ids,
            holder=self.lease.holder if self.lease else "",
        )
        return load_learner(self.store, self.learner)

    def summary(self, result: MatchResult) -> dict[str, Any]:
        summary = result.as_json()
        if self.learn:
            summary["coverage_after"] = self.coverage
        return summary
