"""What the dialog so far says about how reliable this teacher is.

Why a module of its own: the `learned` policy estimates the teacher's error rate from it,
and the environment's observation shows it, and the two must read the same answers.
"""

from __future__ import annotations

from collections import Counter
from functools import lru_cache
from typing import NamedTuple

import numpy as np

from showme.service.dialog.actions import prior_of
from showme.service.knowledge.learner import LearnerState

#: The error rates the estimate weighs: from almost never wrong to nearly a coin.
ERROR_GRID = np.linspace(0.0025, 0.45, 180)
_LOG_WRONG = np.log(ERROR_GRID)
_LOG_RIGHT = np.log1p(-ERROR_GRID)


class Evidence(NamedTuple):
    """Counts over every yes/no heard (the coordinates of demonstrations aside)."""

    contradictions: int  # beliefs that heard both a yes and a no: one answer was wrong
    against_prior: int  # answers against the robot's prior (surprises; not all wrong)
    answers: int
    yeses: int


def _heard(state: LearnerState) -> list[tuple[float, int, int]]:
    """(the robot's prior on yes, yeses, noes) of every belief that heard an answer."""
    heard = []
    for rule in state.rules:
        for (component, position), value in rule.beliefs.items():
            if component != "coordinate" and (value.yes or value.no):
                heard.append((prior_of(state, component, position), value.yes, value.no))
    return heard


def evidence(state: LearnerState) -> Evidence:
    contradictions = against = answers = yeses = 0
    for prior, yes, no in _heard(state):
        answers += yes + no
        yeses += yes
        contradictions += bool(yes and no)
        against += no if prior > 0.5 else yes if prior < 0.5 else 0
    return Evidence(contradictions, against, answers, yeses)


def error_posterior(state: LearnerState, prior_error: float, prior_answers: float) -> float:
    """The teacher's error rate as the dialog so far makes it likely: the posterior mean
    over `ERROR_GRID` under a Beta prior of mean `prior_error` worth `prior_answers`
    answers. Each belief's answers are explained by either truth, weighed by the robot's
    prior: P(answers | e) = p (1-e)^yes e^no + (1-p) e^yes (1-e)^no.

    Why not count contradictions: a teacher who errs one answer in five contradicts
    themselves only where a question is asked twice, so counts of contradictions put
    such a teacher at 4 % (quarto-squares at noise 0.2, seed 7), and the policy trusted
    most the teacher it should trust least. The likelihood also reads what a single
    answer says: one against a 0.8 prior is four times likelier from an erring teacher.
    """
    heard = Counter(_heard(state))
    return _posterior_mean(prior_error, prior_answers, tuple(sorted(heard.items())))


@lru_cache(maxsize=4096)
def _posterior_mean(
    prior_error: float, prior_answers: float, heard: tuple[tuple[tuple[float, int, int], int], ...]
) -> float:
    """`error_posterior` over the distinct (prior, yeses, noes) and how many beliefs heard
    each: a long dialog repeats a few of them many times, and most questions leave them as
    they were (the cache)."""
    mean = min(max(prior_error, 1e-6), 1 - 1e-6)  # a Beta's mean is strictly inside (0, 1)
    a, b = mean * prior_answers, (1 - mean) * prior_answers
    log_posterior = (a - 1) * _LOG_WRONG + (b - 1) * _LOG_RIGHT
    if heard:
        rows = np.array([(*key, count) for key, count in heard], dtype=float)
        prior = np.clip(rows[:, 0], 1e-6, 1 - 1e-6)  # a prior of certainty still hears answers
        yes, no, count = rows[:, 1], rows[:, 2], rows[:, 3]
        if_yes = np.log(prior)[:, None] + np.outer(yes, _LOG_RIGHT) + np.outer(no, _LOG_WRONG)
        if_no = np.log1p(-prior)[:, None] + np.outer(yes, _LOG_WRONG) + np.outer(no, _LOG_RIGHT)
        log_posterior = log_posterior + count @ np.logaddexp(if_yes, if_no)
    weights = np.exp(log_posterior - log_posterior.max())
    return float((weights * ERROR_GRID).sum() / weights.sum())
