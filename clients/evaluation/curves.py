"""Learning curves: how much of the true rules a policy's learner covers after each exchange.

The numbers behind `showme plot learning`: the sessions `showme eval` runs (in process,
against the simulated teacher), scored after every question exchange with the same
measure against the true rules. A session that ended earlier keeps its final coverage for
the later exchanges, so every curve is the mean over all episodes at every point.
"""

from __future__ import annotations

from dataclasses import dataclass
from statistics import mean

from showme.clients.evaluation.measure import knowledge_report
from showme.clients.evaluation.sessions import run_session
from showme.schema.events import TurnExchanged
from showme.service.knowledge.learner import LearnerState, evolve


@dataclass(frozen=True)
class Curve:
    """Mean coverage after 0, 1, 2, ... question exchanges (index 0: before any)."""

    policy: str
    coverage: tuple[float, ...]
    full_knowledge: tuple[float, ...]
    episodes: int


def session_coverage(
    game: str, policy: str, seed: int, noise: float, p_u: float, max_turns: int | None
) -> list[tuple[float, bool]]:
    """(coverage, full knowledge) before the first question and after every question, each
    scored once the exchange's last event (its belief updates) is folded."""
    events = run_session(game, policy, seed, noise=noise, p_u=p_u, max_turns=max_turns).events
    state = LearnerState()
    points: list[tuple[float, bool]] = []
    open_question = False
    for index, event in enumerate(events):
        state = evolve(state, event)
        if isinstance(event, TurnExchanged):
            kind = event.agent.act.type
            if kind == "Start":
                points.append((0.0, False))
            open_question = kind not in ("Start", "Finish")
        last_of_exchange = index + 1 == len(events) or isinstance(events[index + 1], TurnExchanged)
        if open_question and last_of_exchange:
            report = knowledge_report(state)
            points.append((float(report["coverage"]), bool(report["full_knowledge"])))
            open_question = False
    return points


def learning_curve(
    game: str,
    policy: str,
    episodes: int,
    seed: int,
    noise: float = 0.0,
    p_u: float = 1.0,
    max_turns: int | None = None,
) -> Curve:
    runs = [
        session_coverage(game, policy, seed + episode, noise, p_u, max_turns)
        for episode in range(episodes)
    ]
    length = max(len(run) for run in runs)
    padded = [run + [run[-1]] * (length - len(run)) for run in runs]
    return Curve(
        policy=policy,
        coverage=tuple(mean(run[k][0] for run in padded) for k in range(length)),
        full_knowledge=tuple(mean(float(run[k][1]) for run in padded) for k in range(length)),
        episodes=episodes,
    )
