"""A session the engine drives, and how sessions are shown on the wire."""

from __future__ import annotations

from dataclasses import dataclass

from showme.schema.wire import AskQuestion, SessionInfo, SessionState
from showme.service.knowledge.learner import LearnerState
from showme.service.store import SessionSummary

NO_ROBOT = "no robot present: waiting for robotd (or restart dialogd with --no-robot)"
REASONS: dict[str, str] = {
    "teacher": "paused by the teacher",
    "robot": NO_ROBOT,
    "teacher_gone": "the teacher went away: it goes on when they come back",
}


@dataclass
class Live:
    """The learner's state and the question its session waits on."""

    state: LearnerState
    ask: AskQuestion | None = None
    asked_at: float = 0.0
    decide_ms: float = 0.0

    @property
    def session_id(self) -> str:
        return self.state.session_id or ""

    @property
    def owner(self) -> str:
        """The learner's owner, as the engine's `owner_of` has it: a session starts with
        its SessionStarted, which names one, so a live session's learner is never unowned
        (no default here that could disagree with the stream)."""
        assert self.state.owner, f"session {self.session_id} of a learner without an owner"
        return self.state.owner

    @property
    def status(self) -> SessionState:
        s = self.state.status
        return "running" if s == "running" else "paused" if s == "paused" else "finished"

    def info(self) -> SessionInfo:
        s = self.state
        return SessionInfo(
            session_id=self.session_id,
            learner=s.learner,
            game=s.game,
            policy=s.policy,
            status=self.status,
            turn=s.turn,
            reason=REASONS.get(s.paused_by or "teacher") if self.status == "paused" else None,
        )


def info_of_row(row: SessionSummary) -> SessionInfo:
    """A session nobody drives here, as the sessions projection has it."""
    status: SessionState = (
        "running"
        if row.status == "active"
        else "finished"
        if row.status == "finished"
        else "paused"
    )
    return SessionInfo(
        session_id=row.session_id,
        learner=row.learner,
        game=row.game,
        policy=row.policy,
        status=status,
        turn=row.turns,
        reason=row.reason,
    )
