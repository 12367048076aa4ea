"""Learning at the board, on a real SQLite store: a denied claim makes the robot ask about
the belief behind it, an unseen loss makes it ask for a way to win and the teacher shows
the line it lost to; the whole stream, games and lessons, replays."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from showme.clients.cli import main
from showme.clients.evaluation.games import RecordedPlay
from showme.clients.evaluation.measure import knowledge_report
from showme.clients.evaluation.sessions import PAPER_DEMONSTRATIONS, run_session
from showme.clients.referee.reference import reference_player
from showme.clients.simulated.teacher import SimulatedTeacher
from showme.schema.acts import Affirm, Inform, RequestInfo, RequestNewWinCondition, TeacherAct
from showme.schema.events import GameEnded, RuleInitialized, SessionStarted, TurnExchanged
from showme.schema.functions import RemovePiece, WinProperty
from showme.schema.game import CONNECT4
from showme.schema.wire import AskQuestion
from showme.service.play.learned import learned_predicate
from showme.service.play.players import RandomPlayer
from showme.service.play.position import MoveRules
from showme.service.sessions.learners import load_learner
from showme.service.store import EventStore, open_store


class QuantityLiar(SimulatedTeacher):
    """The oracle, except that it says the number of discs does not matter, and sticks to
    it when shown a board one disc short (the picture that checks the belief)."""

    def answer(self, ask: AskQuestion) -> TeacherAct:
        act = ask.question.act
        if isinstance(act, RequestInfo) and act.functions == (WinProperty(feature="quantity"),):
            return Inform(value=False)
        shows_fewer = any(isinstance(f, RemovePiece) for f in getattr(act, "functions", ()))
        if isinstance(act, RequestInfo) and act.visual and shows_fewer:
            return Affirm()
        return super().answer(ask)


def _store(tmp_path: Path) -> EventStore:
    return open_store(f"sqlite:///{tmp_path / 'learners.db'}")


def _events_after(store: EventStore, learner: str, kind: type) -> list:  # type: ignore[type-arg]
    return [r.event for r in store.read(learner) if isinstance(r.event, kind)]


@pytest.mark.slow
def test_a_denied_claim_is_asked_about_and_the_answer_mends_the_belief(tmp_path: Path) -> None:
    store = _store(tmp_path)
    try:
        run_session("connect4", "best", 1, teacher=QuantityLiar(CONNECT4, seed=1), learner="liar",
                    store=store)  # fmt: skip
        careless = load_learner(store, "liar")
        rules = MoveRules(CONNECT4)
        assert len(learned_predicate(careless, rules).patterns[1]) > 69  # threes win for it
        play = RecordedPlay(
            store, "liar", CONNECT4, "random", RandomPlayer("random", rules), 2, 5, learn=True
        )
        result = play.play(4)
        lessons = [e.lesson for e in _events_after(store, "liar", GameEnded) if e.lesson]
        assert lessons and lessons[0].kind == "denied_claim" and len(lessons[0].cells) == 3
        assert any(c is False for r in result.records for c in r.claims)
        lesson_sessions = [e for e in _events_after(store, "liar", SessionStarted)
                           if e.policy == "play"]  # fmt: skip
        assert lesson_sessions
        asked = [
            e.agent.act
            for e in _events_after(store, "liar", TurnExchanged)
            if e.session_id == lesson_sessions[0].session_id
        ]
        assert isinstance(asked[1], RequestInfo)
        assert asked[1].functions == (WinProperty(feature="quantity"),)
        mended = load_learner(store, "liar")
        assert mended.lesson is None
        assert len(learned_predicate(mended, rules).patterns[1]) == 69
    finally:
        store.close()


@pytest.mark.slow
def test_an_unseen_loss_is_shown_again_and_then_seen(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    store = _store(tmp_path)
    try:
        run_session("connect4", "scripted", 0, script=PAPER_DEMONSTRATIONS, learner="ada",
                    store=store)  # fmt: skip
        before = knowledge_report(load_learner(store, "ada"))["coverage"]
        reference = reference_player(CONNECT4, 2)
        play = RecordedPlay(store, "ada", CONNECT4, "reference", reference, 2, 3, learn=True)
        result = play.play(3)
        first = result.records[0]
        assert first.result == "opponent" and first.unseen_loss and first.lesson is not None
        ended = _events_after(store, "ada", GameEnded)[0]
        assert ended.lesson == first.lesson
        demos = _events_after(store, "ada", RuleInitialized)
        shown = demos[2]  # after the paper's two demonstrations
        assert tuple(sorted(c for c, _ in shown.pattern)) == first.lesson.cells
        questions = [e.agent.act for e in _events_after(store, "ada", TurnExchanged)]
        assert any(isinstance(q, RequestNewWinCondition) for q in questions[8:])
        after = knowledge_report(load_learner(store, "ada"))["coverage"]
        assert after > before
        assert play.coverage == sorted(play.coverage) and play.coverage[0] > before
    finally:
        store.close()
    log = tmp_path / "ada.jsonl"
    assert main(["export", "--learner", "ada", "--db", str(tmp_path / "learners.db"),
                 "-o", str(log)]) == 0  # fmt: skip
    assert main(["replay", str(log)]) == 0
    lines = log.read_text().splitlines()
    at = next(i for i, line in enumerate(lines) if '"MovePlayed"' in line and '"robot"' in line)
    record = json.loads(lines[at])
    payload = record["payload"]
    payload["cell"] = (payload["cell"] + 1) % 7
    lines[at] = json.dumps(record)
    tampered = tmp_path / "tampered.jsonl"
    tampered.write_text("\n".join(lines) + "\n")
    assert main(["replay", str(tampered)]) == 1
    assert "MovePlayed" in capsys.readouterr().out
