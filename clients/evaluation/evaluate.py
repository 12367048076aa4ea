"""`showme eval`: many sessions of one policy against the simulated teacher, summarised."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from statistics import mean, median
from typing import Any

from showme.clients.evaluation.measure import knowledge_report
from showme.clients.evaluation.sessions import run_session
from showme.clients.evaluation.workers import run_all
from showme.schema.events import TurnExchanged
from showme.schema.game import game_spec
from showme.service.knowledge.learner import LearnerState


@dataclass(frozen=True)
class Episode:
    """One session of an evaluation: everything a worker needs to run it."""

    game: str
    policy: str
    seed: int
    teacher: str
    noise: float
    max_turns: int | None
    p_u: float
    keep_state: bool


@dataclass(frozen=True)
class EpisodeFigures:
    """What a worker sends back of one session (the learner itself only when asked)."""

    row: dict[str, Any]
    decide_ms: list[float]
    teaching_s: float
    scoring_s: float
    state: LearnerState | None


def run_episode(episode: Episode) -> EpisodeFigures:
    """One session against the simulated teacher, scored against the true rules."""
    started = time.perf_counter()
    result = run_session(
        episode.game,
        episode.policy,
        episode.seed,
        teacher_kind=episode.teacher,
        noise=episode.noise,
        max_turns=episode.max_turns,
        p_u=episode.p_u,
    )
    taught = time.perf_counter()
    report = knowledge_report(result.state)
    row = {
        "seed": episode.seed,
        "turns": result.question_turns,
        "coverage": report["coverage"],
        "precision": report["precision"],
        "full_knowledge": bool(report["full_knowledge"]),
    }
    decide_ms = [
        e.timings["decide_ms"]
        for e in result.events
        if isinstance(e, TurnExchanged) and "decide_ms" in e.timings
    ]
    kept = result.state if episode.keep_state else None
    return EpisodeFigures(row, decide_ms, taught - started, time.perf_counter() - taught, kept)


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
    workers: int = 1,
) -> dict[str, Any]:
    """The policy's learning figures, and `decide_ms_median`, the median time the engine
    took to decide a question (the policy and the question's boards, as recorded in every
    exchange); with `play`, also its `play_score` against the reference
    (`match.play_score`). The sessions run on `workers` processes (`workers.run_all`):
    every figure but the timings is the same for any number of workers.

    `sessions_per_s` is sessions per second of the sessions' own wall clock: the run's
    wall clock, less the share of it the workers spent scoring sessions against the true
    rules (scoring them is not teaching them), and without the play. `per_episode` keeps
    each session's seed, turns and knowledge: two policies meet the same teacher on a
    seed, so their rows compare seed by seed (`tools/learn_table.py --compare`), which a
    mean hides."""
    todo = [
        Episode(game, policy, seed + i, teacher, noise, max_turns, p_u, keep_state=play > 0)
        for i in range(episodes)
    ]
    started = time.perf_counter()
    done = run_all(run_episode, todo, workers, progress)
    wall = time.perf_counter() - started
    per_episode = [d.row for d in done]
    decide_ms = [ms for d in done for ms in d.decide_ms]
    teaching_s = sum(d.teaching_s for d in done)
    teaching = wall * teaching_s / max(teaching_s + sum(d.scoring_s for d in done), 1e-12)
    row: dict[str, Any] = {
        "game": game,
        "policy": policy,
        "teacher": teacher,
        "episodes": episodes,
        "noise": noise,
        "p_u": p_u,
        "workers": workers,
        "turns_mean": mean(e["turns"] for e in per_episode),
        "turns_max": max(e["turns"] for e in per_episode),
        "coverage_mean": mean(e["coverage"] for e in per_episode),
        "precision_mean": mean(e["precision"] for e in per_episode),
        "full_knowledge_rate": sum(e["full_knowledge"] for e in per_episode) / episodes,
        "sessions_per_s": episodes / teaching if teaching > 0 else float("inf"),
        "decide_ms_median": median(decide_ms) if decide_ms else 0.0,
        "per_episode": per_episode,
    }
    if play:
        from showme.clients.referee.match import play_score  # only when asked: it is heavy

        learners = [d.state for d in done if d.state is not None]
        row["play_score"] = play_score(game_spec(game), learners, play, play_depth, seed)
    return row
