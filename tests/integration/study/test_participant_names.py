"""A learner one participant of a study teaches is theirs: a start by another participant
(or by a start that names none) is refused with `conflict`, and the session it would have
superseded goes on, on a real SQLite store and the one session engine."""

from __future__ import annotations

from pathlib import Path

from showme.clients.evaluation.sessions import local_engine
from showme.schema.wire import ErrorReply, SessionInfo, SessionParams, StartSession
from showme.service.sessions.ports import RandomSessionIds
from showme.service.store import open_store


def _start(learner: str, participant: str | None) -> StartSession:
    params = SessionParams(study="pilot", participant=participant, condition="best")
    return StartSession(
        learner=learner, game="connect4", params=params.as_params() if participant else {}
    )


def test_another_participant_never_supersedes_a_participants_session(tmp_path: Path) -> None:
    store = open_store(f"sqlite:///{tmp_path / 'names.db'}")
    engine = local_engine(store, RandomSessionIds())
    first = engine.handle(_start("pilot-p01-1", "p01"))
    assert isinstance(first, SessionInfo)
    written = len(store.read_all())
    for intruder in ("p02", None):
        refused = engine.handle(_start("pilot-p01-1", intruder))
        assert isinstance(refused, ErrorReply) and refused.code == "conflict", refused
        assert "is taught by participant p01" in refused.message
    assert len(store.read_all()) == written  # nothing written, nothing superseded
    assert store.session(first.session_id) is not None
    assert all(e.type != "SessionFinished" for e in (r.event for r in store.read_all()))

    again = engine.handle(_start("pilot-p01-1", "p01"))  # the participant's own restart
    assert isinstance(again, SessionInfo) and again.session_id != first.session_id

    plain = engine.handle(_start("ada", None))
    assert isinstance(plain, SessionInfo)
    study_start = engine.handle(_start("ada", "p03"))  # a learner from outside the study
    assert isinstance(study_start, ErrorReply) and "outside the study" in study_start.message
    store.close()
