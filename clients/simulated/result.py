"""What a teaching session left, however it was run (in this process, through dialogd):
the learner as it ended and the session's events. The report of it is drawn by
`clients/presentation/session_report.py`, which measures it against the true rules."""

from __future__ import annotations

from dataclasses import dataclass, field

from showme.schema.events import Event, TurnExchanged
from showme.service.knowledge.learner import LearnerState


@dataclass
class SessionResult:
    state: LearnerState
    events: list[Event] = field(default_factory=list)

    @property
    def exchanges(self) -> list[TurnExchanged]:
        return [e for e in self.events if isinstance(e, TurnExchanged)]

    @property
    def question_turns(self) -> int:
        """Question exchanges: every exchange but Start and Finish."""
        return sum(1 for e in self.exchanges if e.agent.act.type not in ("Start", "Finish"))
