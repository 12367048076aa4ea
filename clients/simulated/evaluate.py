"""`showme eval`: many sessions of one policy against the simulated teacher, summarised."""

from __future__ import annotations

import time
from collections.abc import Callable
from statistics import mean, median
from typing import Any

from showme.clients.simulated.measure import knowledge_report
from showme.clients.simulated.sessions import run_session
from showme.schema.events import TurnExchanged
from showme.schema.game import game_spec
from showme.service.knowledge.learner import LearnerState


def evaluate(
    game: str,
    policy: str,
    episodes: int,
    seed: int,
    noise: float = 0.0,
    max_turns: int | None = None,
    p_u: float = 1.0,
    teacher: str = "sim",
    progress: Callable[[], None] | None = None,
    play: int = 0,
    play_depth: int = 4,
) -> dict[str, Any]:
    """The policy's learning figures, and `decide_ms_median`, the median time the engine
    took to decide a question (the policy and the question's boards, as recorded in every
    exchange); with `play`, also its `play_score` against the reference
    (`match.play_score`). `sessions_per_s` counts the sessions' wall clock only: neither
    their scoring against the true rules nor the play is part of it. `per_episode` keeps
    each session's seed, turns and knowledge: two policies meet the same teacher on a
    seed, so their rows compare seed by seed (`tools/learn_table.py --compare`), which a
    mean hides."""
    learners: list[LearnerState] = []
    decide_ms: list[float] = []
    per_episode: list[dict[str, Any]] = []
    elapsed = 0.0  # the sessions' own wall clock: scoring them is not teaching them
    for episode in range(episodes):
        started = time.perf_counter()
        result = run_session(
            game,
            policy,
            seed + episode,
            teacher_kind=teacher,
            noise=noise,
            max_turns=max_turns,
            p_u=p_u,
        )
        elapsed += time.perf_counter() - started
        learners.append(result.state)
        report = knowledge_report(result.state)
        per_episode.append(
            {
                "seed": seed + episode,
                "turns": result.question_turns,
                "coverage": report["coverage"],
                "precision": report["precision"],
                "full_knowledge": bool(report["full_knowledge"]),
            }
        )
        decide_ms += [
            e.timings["decide_ms"]
            for e in result.events
            if isinstance(e, TurnExchanged) and "decide_ms" in e.timings
        ]
        if progress:
            progress()
    row: dict[str, Any] = {
        "game": game,
        "policy": policy,
        "teacher": teacher,
        "episodes": episodes,
        "noise": noise,
        "p_u": p_u,
        "turns_mean": mean(e["turns"] for e in per_episode),
        "turns_max": max(e["turns"] for e in per_episode),
        "coverage_mean": mean(e["coverage"] for e in per_episode),
        "precision_mean": mean(e["precision"] for e in per_episode),
        "full_knowledge_rate": sum(e["full_knowledge"] for e in per_episode) / episodes,
        "sessions_per_s": episodes / elapsed if elapsed > 0 else float("inf"),
        "decide_ms_median": median(decide_ms) if decide_ms else 0.0,
        "per_episode": per_episode,
    }
    if play:
        from showme.clients.simulated.match import play_score  # only when asked: it is heavy

        spec = game_spec(game)
        row["play_score"] = play_score(spec, learners, play, play_depth, seed)
    return row
