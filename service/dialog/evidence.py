"""What the dialog so far says about how reliable this teacher is.

Why a module of its own: the `learned` policy estimates the teacher's error rate from it,
and the environment's observation shows it, and the two must count the same things.
"""

from __future__ import annotations

from typing import NamedTuple

from showme.service.dialog.actions import prior_of
from showme.service.knowledge.learner import LearnerState


class Evidence(NamedTuple):
    """Counts over every yes/no heard (the coordinates of demonstrations aside)."""

    contradictions: int  # beliefs that heard both a yes and a no: one answer was wrong
    against_prior: int  # answers against the robot's prior (surprises; not all wrong)
    answers: int
    yeses: int


def evidence(state: LearnerState) -> Evidence:
    contradictions = against = answers = yeses = 0
    for rule in state.rules:
        for (component, position), value in rule.beliefs.items():
            if component == "coordinate":
                continue
            answers += value.yes + value.no
            yeses += value.yes
            contradictions += bool(value.yes and value.no)
            prior = prior_of(state, component, position)
            against += value.no if prior > 0.5 else value.yes if prior < 0.5 else 0
    return Evidence(contradictions, against, answers, yeses)
