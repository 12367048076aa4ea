"""Who may open what in a served study: a token's grant against the study's plans.

A participant's token opens the learners of their own plan and nothing else; the
experimenter's opens every participant's progress and no learner. Every request and every
WebSocket message is checked here before it reaches dialogd (`clients/study/desk.py`).
Pure but for the clock, which comes in as a function.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

from showme.clients.study.assignment import Plan, assign
from showme.clients.study.study_file import StudyFile
from showme.clients.web.tokens import Grant, Role, TokenRefused, check_token, sign_token


@dataclass
class Access:
    study: StudyFile
    secret: bytes
    clock: Callable[[], float] = time.time
    plans: dict[str, Plan] = field(init=False)

    def __post_init__(self) -> None:
        self.plans = {plan.participant: plan for plan in assign(self.study)}

    def grant(self, token: str | None, role: Role | None = None) -> Grant:
        """The grant of `token` (for `role`, when given); TokenRefused otherwise."""
        if not token:
            raise TokenRefused("malformed", "no token: open the link you were given")
        grant = check_token(self.secret, token, now=self.clock(), study=self.study.name)
        if role is not None and grant.role != role:
            raise TokenRefused("forged", f"this is for the {role}, not for the {grant.role}")
        if grant.participant is not None and grant.participant not in self.plans:
            raise TokenRefused("malformed", f"{grant.participant} is not in the study")
        return grant

    def plan(self, grant: Grant) -> Plan:
        assert grant.participant is not None, "an experimenter has no plan"
        return self.plans[grant.participant]

    def learners(self, grant: Grant) -> tuple[str, ...]:
        """The learners `grant` may open, in the plan's order (none for the experimenter)."""
        if grant.participant is None:
            return ()
        plan = self.plan(grant)
        return tuple(plan.learner(self.study.name, n) for n in range(len(plan.games)))

    def may_open(self, grant: Grant, learner: str) -> bool:
        return learner in self.learners(grant)

    def link_token(self, participant: str | None, expires: int) -> str:
        """The token of a participant's link (None: the experimenter's)."""
        role: Role = "participant" if participant is not None else "experimenter"
        return sign_token(self.secret, Grant(self.study.name, role, participant, expires))
