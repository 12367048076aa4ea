"""The request that starts a participant's session: the one place a study's plan, its
condition and its tags become a `StartSession`, for `showme study serve` and the tests."""

from __future__ import annotations

from showme.clients.study.assignment import Plan
from showme.clients.study.study_file import StudyFile
from showme.schema.wire import SessionParams, StartSession


def start_request(study: StudyFile, plan: Plan, index: int, teacher: str = "web") -> StartSession:
    """Start the participant's `index`-th game (from 0) of their plan under their condition.
    The seed is the participant's number, so a rerun of the study draws the same questions
    for the same answers; the session is tagged with the study, participant and condition."""
    condition = study.condition(plan.condition)
    params = SessionParams(
        p_u=condition.p_u,
        max_turns=condition.max_turns,
        study=study.name,
        participant=plan.participant,
        condition=plan.condition,
    )
    return StartSession(
        learner=plan.learner(study.name, index),
        game=plan.games[index],
        policy=condition.policy,
        seed=int(plan.participant.removeprefix("p")),
        params=params.as_params(),
        teacher=teacher,
    )
