"""Games hosted by the session engine, on a real SQLite file: the verdicts a teacher gives
are what the stream records, a move waiting for a verdict is not committed until it comes,
and an engine started afresh on the store (a dialogd after a crash) takes the game up at
its last committed move and asks again for what was lost with the old one."""

from __future__ import annotations

from pathlib import Path

import pytest

from showme.clients.evaluation.sessions import PAPER_DEMONSTRATIONS, local_engine, run_session
from showme.schema.events import GameEnded, MovePlayed
from showme.schema.game import CONNECT4
from showme.schema.wire import ErrorReply, GameView, GetGame, JudgeClaim, PlayMove, StartGame
from showme.service.store import EventStore, open_store
from tests.integration.play.test_learning_from_play import QuantityLiar


def _store(tmp_path: Path) -> EventStore:
    return open_store(f"sqlite:///{tmp_path / 'learners.db'}")


def _view(reply: object) -> GameView:
    assert isinstance(reply, GameView), reply
    return reply


def _moves(store: EventStore, learner: str) -> list[MovePlayed]:
    return [r.event for r in store.read(learner) if isinstance(r.event, MovePlayed)]


@pytest.mark.slow
def test_a_denied_claim_is_recorded_and_the_game_goes_on(tmp_path: Path) -> None:
    store = _store(tmp_path)
    try:
        run_session("connect4", "best", 1, teacher=QuantityLiar(CONNECT4, seed=1), learner="liar",
                    store=store)  # fmt: skip
        engine = local_engine(store)
        view = _view(engine.handle(StartGame(learner="liar", depth=2)))
        columns = iter([c for _ in range(6) for c in (0, 6, 1, 5, 2, 4, 3)])
        denied = None
        while view.waiting != "over":
            if view.waiting == "verdict":
                assert view.pending is not None
                committed = len(_moves(store, "liar"))
                assert committed == view.ply  # the move waiting for a verdict is not in yet
                verdict = len(view.claim_cells) == 4
                if not verdict and denied is None:
                    denied = view.pending
                view = _view(engine.handle(JudgeClaim(learner="liar", ply=view.ply,
                                                      verdict=verdict)))  # fmt: skip
                continue
            reply = engine.handle(PlayMove(learner="liar", ply=view.ply, cell=_cell(view, columns)))
            while isinstance(reply, ErrorReply):
                assert reply.code == "illegal_move"
                reply = engine.handle(
                    PlayMove(learner="liar", ply=view.ply, cell=_cell(view, columns))
                )
            view = _view(reply)
        assert denied is not None
        recorded = _moves(store, "liar")[denied.ply]
        assert (recorded.by, recorded.cell, recorded.claim) == (denied.by, denied.cell, False)
        ended = [r.event for r in store.read("liar") if isinstance(r.event, GameEnded)][-1]
        assert ended.lesson is not None and ended.lesson.kind == "denied_claim"
        assert ended.lesson.player == denied.player and len(ended.lesson.cells) == 3
        assert view.lesson == ended.lesson and view.result == ended.result
    finally:
        store.close()


def _cell(view: GameView, columns: object) -> int:
    """The lowest free cell of the next column (the person's choice)."""
    taken = {m.cell for m in view.moves}
    column = next(columns)  # type: ignore[call-overload]
    return next((c for c in range(column, 42, 7) if c not in taken), 99)


def test_a_false_win_denied_by_the_teacher_and_a_restart_lose_nothing(tmp_path: Path) -> None:
    store = _store(tmp_path)
    try:
        run_session("connect4", "scripted", 0, script=PAPER_DEMONSTRATIONS, learner="ada",
                    store=store)  # fmt: skip
        engine = local_engine(store)
        view = _view(engine.handle(StartGame(learner="ada", depth=2)))
        assert view.robot_player == 1 and len(view.moves) == 1  # the robot opened
        first = engine.handle(PlayMove(learner="ada", ply=1, cell=0, won=True, cells=(0,)))
        asked = _view(first)
        assert asked.waiting == "verdict" and "does not see a win" in asked.question
        assert len(_moves(store, "ada")) == 1  # held until the verdict
        again = engine.handle(PlayMove(learner="ada", ply=1, cell=6))
        assert isinstance(again, ErrorReply) and again.code == "out_of_turn"
        view = _view(engine.handle(JudgeClaim(learner="ada", ply=1, verdict=False)))
        moves = _moves(store, "ada")
        assert [(m.by, m.ply) for m in moves] == [("robot", 0), ("opponent", 1), ("robot", 2)]
        assert moves[1].cell == 0 and moves[1].claim is None  # the denied win: just a move
        assert view.waiting == "move" and view.ply == 3
        held = _view(engine.handle(PlayMove(learner="ada", ply=3, cell=7, won=True, cells=(0, 7))))
        assert held.waiting == "verdict"
        restarted = local_engine(store)  # the old engine's memory is gone
        back = _view(restarted.handle(GetGame(learner="ada")))
        assert back.waiting == "move" and back.ply == 3 and back.moves == view.moves
        late = restarted.handle(JudgeClaim(learner="ada", ply=3, verdict=True))
        assert isinstance(late, ErrorReply) and late.code == "out_of_turn"
        assert len(_moves(store, "ada")) == 3
    finally:
        store.close()
