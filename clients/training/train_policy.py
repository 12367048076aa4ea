"""`showme train-policy`: the `learned` policy's five numbers by direct policy search,
and its grouping limit chosen again on a grid of many episodes.

The policy (`service/dialog/learned_policy.py`) is `best` with its doubt of the teacher
estimated within the dialog; what is learned is the prior of that estimate (an error
rate and its weight in answers), the threshold the estimate's own pictures must reach,
the turn cost, and below what chance of a wrong belief two pictures are shown as one.
The floor is not searched: it is at stake 0 (`FLOOR_STAKE`), so every picture `best`
would show is shown, and the estimate only adds pictures (a teacher who errs) or groups
them (one who does not). Why: a searched floor lets a lower estimate drop pictures that
`best` shows, and those pictures are what keeps precision at noise (quarto-squares at
noise 0.2, the held-out variant at 0.1).

Five numbers that set *how much and how to verify* are few enough to search directly; a
linear fit of advantages over the 21 action slots does not beat `best` on validation,
because the states where checking pays are rare and such a fit has false positives there.

The search is the cross-entropy method over `DialogEnv` episodes (training games only:
`HELD_OUT` is never drawn), with common random numbers: every round draws a batch of
episode seeds, and every candidate of the round (the current mean, `best` itself, and
`population` draws around the mean) plays the same episodes, so their returns differ by
what they asked, not by the teacher's luck. The return is knowledge by the true rules
minus `TURN_PENALTY` a question; a candidate is scored by its paired difference from
`best` on each episode, a loss weighing `LOSS_WEIGHT` times a gain (`paired_score`),
because the aim is no game and teacher worse than `best`: a mean return lets many small
savings of turns outweigh a few lost rules. The `elite` best candidates set the next
mean and spread.

Then the grouping limit is chosen again (`refine_grouping`): the final mean with each
limit of `GROUP_GRID` plays `REFINE` episodes of their own, and the limit that scores
best against `best` is kept. A grouped picture loses knowledge only where one of its
beliefs is wrong and the teacher errs on the picture too, a few sessions in a thousand
that the rounds' batches do not see (a limit near 0.26 ends a few percent of the held-out
variant's sessions at noise 0.2 knowing less than `best`, docs/learning.md). Such losses
need a training game where a belief the picture groups is false: `tictactoe-4x4-straight`
(no diagonals) is that game, the held-out variant's sibling on another board; without it
the training world had no false "turned" to lose on.

At the end the final mean and `best` play the same validation episodes (their own seeds,
drawn before training); the file keeps the mean only when its paired score is above 0
and no condition (game x teacher band) loses to `best` beyond its standard error
(`losing_conditions`), else `best`'s numbers. Everything is
drawn from the seed: the same arguments write the same file.
"""

from __future__ import annotations

import math
import random
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from functools import partial
from statistics import mean, stdev
from typing import Any

import numpy as np

from showme.clients.evaluation.workers import run_all
from showme.clients.training.dialog_env import (
    HELD_OUT,
    TRAINING_GAMES,
    TURN_PENALTY,
    DialogEnv,
    TeacherDraw,
)
from showme.service.dialog.learned_policy import (
    BEST,
    PARAM_NAMES,
    Params,
    decide,
    params_to_json,
)
from showme.service.dialog.verification import is_grouped

#: Where the search starts and how widely, in its own coordinates (`to_params`): near
#: `best` (error 0.1, threshold 0.01, turn cost 0.3), the prior worth 20 answers.
#: Grouping the rule's and the game's pictures (`group_below`) starts at a 15 % chance that
#: one of their beliefs is wrong, and 0 means never.
START = np.array([math.log(0.1), math.log(20.0), math.log(0.01), 0.3, 0.15])
SPREAD = np.array([1.0, 1.0, 1.0, 0.1, 0.1])
#: Every belief `best` would check is checked, whatever the estimate (`Doubt.keep_stake`).
FLOOR_STAKE = 0.0
#: No coordinate's spread falls below this share of its start: the search keeps looking.
FLOOR = 0.05
POPULATION = 14
ELITE = 4
#: What an episode's loss against `best` weighs against a gain of the same size. The
#: aim is no row worse than `best`, not the higher mean: a mean lets many small savings
#: of turns outweigh a few lost rules.
LOSS_WEIGHT = 10.0
#: The grouping limits the search's result is tried with at the end (`refine_grouping`),
#: on episodes of their own: 0 (never, as `best`) to past where the search has stood.
GROUP_GRID = (0.0, 0.01, 0.02, 0.03, 0.05, 0.08, 0.12, 0.18, 0.26, 0.35)
#: How many episodes that comparison plays. A grouped picture loses knowledge only when
#: one of its beliefs is wrong and the teacher errs on it too: in a few episodes of a
#: thousand, each weighing `LOSS_WEIGHT` times its loss, which the search's 200 episodes
#: a round cannot see.
REFINE = 2000


def to_params(z: np.ndarray) -> Params:
    """Search coordinates to parameters: logs for the rates and the pseudo-count (they
    span decades), weights and the turn cost kept from going negative."""
    return Params(
        prior_error=math.exp(float(z[0])),
        prior_answers=math.exp(float(z[1])),
        threshold=math.exp(float(z[2])),
        turn_cost=max(0.0, float(z[3])),
        keep_stake=FLOOR_STAKE,
        group_below=max(0.0, float(z[4])),
    )


def episode_return(env: DialogEnv, params: Params, seed: int) -> float:
    env.reset(seed=seed)
    return env.run(lambda state: decide(state, params))


@dataclass(frozen=True)
class Episodes:
    """Episodes for a worker (`workers.run_all`): the environment as data, since a
    worker builds its own, and an episode is a function of it, the parameters and the
    seed. `limits`: play the episode at each grouping limit (`refine_grouping`)."""

    games: tuple[tuple[str, float], ...]
    teacher: TeacherDraw | None
    turn_penalty: float
    max_turns: int
    params: Params
    seed: int
    limits: tuple[float, ...] = ()

    @classmethod
    def of(cls, env: DialogEnv, params: Params, seed: int, **more: Any) -> Episodes:
        setting = (env.games, env.fixed_teacher, env.turn_penalty, env.max_turns)
        return cls(*setting, params, seed, **more)


_ENVIRONMENTS: dict[tuple[Any, ...], DialogEnv] = {}


def play_episodes(task: Episodes) -> list[float]:
    """The task's episode's return, or its returns at each of its grouping limits."""
    setting = (task.games, task.teacher, task.turn_penalty, task.max_turns)
    env = _ENVIRONMENTS.get(setting) or _ENVIRONMENTS.setdefault(setting, DialogEnv(*setting))
    if not task.limits:
        return [episode_return(env, task.params, task.seed)]
    return grid_returns(env, task.params, task.limits, task.seed)


def _each(progress: Callable[[int], None] | None) -> Callable[[], None] | None:
    """`progress` told of one step at a time."""
    return None if progress is None else partial(progress, 1)


def batch_returns(
    env: DialogEnv,
    batches: Sequence[tuple[Params, Sequence[int]]],
    workers: int = 1,
    progress: Callable[[int], None] | None = None,
) -> list[list[float]]:
    """The returns of each `(params, seeds)` batch, its episodes on `workers` processes."""
    tasks = [Episodes.of(env, params, seed) for params, seeds in batches for seed in seeds]
    done = run_all(play_episodes, tasks, workers, _each(progress))
    returns, at = [], 0
    for _, seeds in batches:
        returns.append([r for (r,) in done[at : at + len(seeds)]])
        at += len(seeds)
    return returns


def batch_return(
    env: DialogEnv, params: Params, seeds: Sequence[int], workers: int = 1
) -> list[float]:
    return batch_returns(env, [(params, seeds)], workers)[0]


def paired_score(
    returns: Sequence[float], baseline: Sequence[float], loss_weight: float = LOSS_WEIGHT
) -> float:
    """A candidate against `best` on the same episodes: the mean of the per-episode
    differences, a loss weighing `loss_weight` times a gain (0 for `best` itself)."""
    gaps = [a - b for a, b in zip(returns, baseline, strict=True)]
    return mean(g if g >= 0 else loss_weight * g for g in gaps)


def grouped_any(env: DialogEnv) -> bool:
    """Whether the episode just played showed a grouped picture."""
    return any(is_grouped(formal) for _, formal in env.state.asked)


def refine_grouping(
    env: DialogEnv,
    params: Params,
    seeds: Sequence[int],
    baseline: Sequence[float],
    loss_weight: float = LOSS_WEIGHT,
    progress: Callable[[int], None] | None = None,
    workers: int = 1,
) -> tuple[Params, dict[str, float]]:
    """`params` with the grouping limit of `GROUP_GRID` (or its own) that scores best
    against `best` on `seeds` (`paired_score`; a tie goes to the lower limit, which
    groups less), and each limit's score. Why a grid after the search: the search's
    batches are too small to see the rare large losses of grouping, and the other four
    numbers are not (their effects are in most episodes).

    Cheap because a dialog groups only where the highest limit would: until a grouped
    picture is shown, every limit asks the same questions of the same teacher, and at
    each state a lower limit groups less. So an episode the highest limit plays without
    a grouped picture is the same episode for every limit, and is played once."""
    limits = sorted({*GROUP_GRID, params.group_below})
    tasks = [Episodes.of(env, params, seed, limits=tuple(limits)) for seed in seeds]
    grids = run_all(play_episodes, tasks, workers, _each(progress))
    returns = {g: [grid[i] for grid in grids] for i, g in enumerate(limits)}
    scores = {g: paired_score(returns[g], baseline, loss_weight) for g in limits}
    chosen = max(limits, key=lambda g: (round(scores[g], 9), -g))
    return replace(params, group_below=chosen), {str(g): round(s, 5) for g, s in scores.items()}


def grid_returns(env: DialogEnv, params: Params, limits: Sequence[float], seed: int) -> list[float]:
    """One episode's return at each of `limits` (ascending), played once where the
    highest limit shows no grouped picture (`refine_grouping`)."""
    highest = episode_return(env, replace(params, group_below=limits[-1]), seed)
    if not grouped_any(env):  # read before the next episode replaces the state
        return [highest] * len(limits)
    lower = [episode_return(env, replace(params, group_below=g), seed) for g in limits[:-1]]
    return [*lower, highest]


def condition(env: DialogEnv, seed: int) -> str:
    """An episode's game and teacher band, as the table of docs/learning.md has them: the oracle
    (reticent or not) without noise, with noise 0.05-0.1 or 0.15-0.2, or the yes-sayer."""
    env.reset(seed=seed)
    noise = env.draw.noise
    if env.draw.kind == "yes":
        band = "yes"
    else:
        band = "noise 0" if noise == 0 else "noise 0.1" if noise <= 0.1 else "noise 0.2"
    return f"{env.game} {band}"


def losing_conditions(
    conditions: Sequence[str], returns: Sequence[float], baseline: Sequence[float]
) -> dict[str, float]:
    """The conditions where the candidate's mean difference from `best` is below minus
    its standard error (one episode: below zero), with that mean: knowledge lost beyond
    what sampling explains, which the shipping rule does not accept."""
    gaps: dict[str, list[float]] = {}
    for key, a, b in zip(conditions, returns, baseline, strict=True):
        gaps.setdefault(key, []).append(a - b)
    losing = {}
    for key, values in sorted(gaps.items()):
        error = stdev(values) / math.sqrt(len(values)) if len(values) > 1 else 0.0
        if mean(values) < -error - 1e-9:
            losing[key] = round(mean(values), 4)
    return losing


def train(
    episodes: int,
    seed: int,
    rounds: int = 10,
    validation: int = 300,
    population: int = POPULATION,
    turn_penalty: float = TURN_PENALTY,
    loss_weight: float = LOSS_WEIGHT,
    progress: Callable[[int], None] | None = None,
    refine: int = REFINE,
    workers: int = 1,
) -> dict[str, Any]:
    """Search; the policy file's content (parameters, provenance, the training curve),
    the same for the same arguments (no clock in it) whatever the number of `workers`
    playing the episodes. `episodes`: the batch every candidate of a round plays."""
    rng = random.Random(f"train:{seed}")
    draws = np.random.default_rng(rng.randrange(1 << 30))
    env = DialogEnv(turn_penalty=turn_penalty)
    validation_seeds = [rng.randrange(1 << 30) for _ in range(validation)]
    refine_seeds = [rng.randrange(1 << 30) for _ in range(refine)]
    mu, sigma = START.copy(), SPREAD.copy()
    elite = min(ELITE, population)
    curve: list[float] = []
    history: list[dict[str, Any]] = []
    for index in range(rounds):
        seeds = [rng.randrange(1 << 30) for _ in range(episodes)]
        zs = [mu.copy()] + [mu + sigma * draws.standard_normal(len(mu)) for _ in range(population)]
        batches = [(BEST, seeds)] + [(to_params(z), seeds) for z in zs]
        baseline, *returns = batch_returns(env, batches, workers, progress)
        # The mean's episodes are the curve: the policy the search stands at, round by round.
        curve += returns[0]
        scored = [(paired_score(r, baseline, loss_weight), i) for i, r in enumerate(returns)]
        ranked = sorted(scored, key=lambda t: -t[0])[:elite]
        top = np.vstack([zs[i] for _, i in ranked])
        history.append(
            {
                "round": index + 1,
                "mean_return": round(mean(returns[0]), 4),
                "best_return": round(mean(baseline), 4),
                "mean_score": round(scored[0][0], 4),
                "elite_score": round(ranked[0][0], 4),
                "elite_return": round(mean(returns[ranked[0][1]]), 4),
                "mean": params_to_json(to_params(mu)),
            }
        )
        mu = top.mean(axis=0)
        sigma = np.maximum(top.std(axis=0), FLOOR * np.maximum(np.abs(START), SPREAD))
    searched = to_params(mu)
    (refine_baseline,) = batch_returns(env, [(BEST, refine_seeds)], workers, progress)
    found, grid = refine_grouping(
        env, searched, refine_seeds, refine_baseline, loss_weight, progress, workers
    )
    batches = [(found, validation_seeds), (BEST, validation_seeds)]
    found_returns, best_returns = batch_returns(env, batches, workers, progress)
    found_score, best_score = mean(found_returns), mean(best_returns)
    score = paired_score(found_returns, best_returns, loss_weight)
    conditions = [condition(env, s) for s in validation_seeds]
    losing = losing_conditions(conditions, found_returns, best_returns)
    # Ship only a policy ahead of `best` with losses weighed and losing in no condition.
    shipped = found if score > 1e-9 and not losing else BEST
    return {
        "params": params_to_json(shipped),
        "param_names": list(PARAM_NAMES),
        "method": "cross-entropy method over the doubt of the teacher (a posterior error rate), "
        "common random numbers, "
        "paired against best with a loss weighing loss_weight times a gain",
        "seed": seed,
        "episodes": episodes,
        "rounds": rounds,
        "population": population,
        "held_out": HELD_OUT,
        "games": [g for g, _ in TRAINING_GAMES],
        "turn_penalty": turn_penalty,
        "loss_weight": loss_weight,
        "validation_return": {
            "imitation": round(best_score, 4),
            "rounds": [round(best_score, 4), round(found_score, 4)],
            "searched": params_to_json(searched),
            "refined": params_to_json(found),
            "paired_score": round(score, 4),
            "loss_weight": loss_weight,
            "losing_conditions": losing,
            "shipped": "searched" if shipped is found else "best",
        },
        "refine": refine,
        "grouping_scores": grid,
        "history": history,
        "curve": [round(r, 3) for r in curve],
    }


def steps_of(
    episodes: int,
    rounds: int = 10,
    validation: int = 300,
    population: int = POPULATION,
    refine: int = REFINE,
) -> int:
    """How many steps of `train`'s progress there are, for a progress bar (the grid's
    episodes count once each: most are played once, `refine_grouping`)."""
    return rounds * episodes * (population + 2) + 2 * validation + 2 * refine
