"""`showme train-policy`: approximate policy iteration of the learned dialog policy.

Fitting Q-values of whole dialogs with a linear function failed here: the value of a state
varies far more than the difference between its questions, and a linear fit of it chose
worse than `best` (about half the return on validation episodes). So the policy learns
*advantages* over a base policy instead, by rollouts in `DialogEnv`:

1. Play an episode with the base policy (the first round: `best`, imitated exactly).
2. At a few of its states, try every slot the policy decides among (finish, `best`'s pick,
   verifying an answer: `learned_policy.decisions`): ask it (or finish), then let the base
   policy go on to the end, on a clone of the episode so the teacher's draws are shared
   (common random numbers). The slot's advantage is its return minus the base choice's.
3. Fit a linear advantage on the difference of Q-features (ridge: shrunk towards "no
   better than the base"): the next round's policy chooses the slot of the highest
   advantage, with a margin for `best`'s own pick (of `MARGINS`, the one that scores
   highest on the validation episodes).

Each round's policy is scored on the same validation episodes as `best`'s imitation; the
file keeps the round that scored highest (the imitation itself when none beat it).
Everything is drawn from the seed, so the same seed and episodes write the same file.
"""

from __future__ import annotations

import random
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from statistics import mean
from typing import Any

import numpy as np

from showme.clients.simulated.dialog_env import (
    HELD_OUT,
    TRAINING_GAMES,
    TURN_PENALTY,
    DialogEnv,
)
from showme.service.dialog.learned_policy import (
    Q_SIZE,
    SLOTS,
    choose,
    decisions,
    imitation_weights,
    q_features,
)

RIDGE = 20.0
#: States per episode at which every allowed slot is tried.
BRANCH_STATES = 3
#: What a deviation from `best`'s pick must be expected to gain, tried from the least:
#: a linear fit of rare gains has false positives, and a larger margin keeps fewer.
MARGINS = (TURN_PENALTY / 2, 3 * TURN_PENALTY, 6 * TURN_PENALTY)


@dataclass
class Samples:
    """Rows: Q-features of a slot minus those of the base choice; targets: its advantage."""

    rows: list[np.ndarray] = field(default_factory=list)
    targets: list[float] = field(default_factory=list)


def finish_episode(env: DialogEnv, weights: Sequence[float], vector: list[float]) -> float:
    """Play the policy of `weights` from here to the end; the return."""
    total = 0.0
    while True:
        obs, reward, terminated, truncated, _ = env.step(choose(vector, weights))
        total += reward
        vector = obs.tolist()
        if terminated or truncated:
            return total


def branch(env: DialogEnv, weights: Sequence[float], vector: list[float], slot: int) -> float:
    """The return of asking `slot` here, then following the policy of `weights`."""
    twin = env.clone()
    obs, reward, terminated, truncated, _ = twin.step(slot)
    if terminated or truncated:
        return float(reward)
    return float(reward) + finish_episode(twin, weights, obs.tolist())


def play_episode(
    env: DialogEnv,
    weights: Sequence[float],
    seed: int,
    rng: random.Random,
    samples: Samples | None = None,
) -> float:
    """One episode of the policy of `weights`, its return; with `samples`, every allowed
    slot is also tried at `BRANCH_STATES` of its states and the advantages kept."""
    obs, _ = env.reset(seed=seed)
    vector = obs.tolist()
    branch_at = set(rng.sample(range(12), BRANCH_STATES)) if samples is not None else set()
    total, turn = 0.0, 0
    while True:
        base = choose(vector, weights)
        if samples is not None and turn in branch_at:
            allowed = [s for s in decisions(vector) if s != base]
            if allowed:
                base_return = branch(env, weights, vector, base)
                base_x = np.asarray(q_features(vector, base))
                for slot in allowed:
                    gain = branch(env, weights, vector, slot) - base_return
                    samples.rows.append(np.asarray(q_features(vector, slot)) - base_x)
                    samples.targets.append(gain)
        obs, reward, terminated, truncated, _ = env.step(base)
        total += reward
        turn += 1
        vector = obs.tolist()
        if terminated or truncated:
            return total


def fit_advantage(samples: Samples) -> np.ndarray:
    """Ridge regression of the advantages on feature differences (no intercept: the base
    choice's advantage is zero by construction)."""
    x = np.vstack(samples.rows)
    y = np.asarray(samples.targets)
    return np.linalg.solve(x.T @ x + RIDGE * np.eye(Q_SIZE), x.T @ y)


def validate(weights: Sequence[float], seeds: Sequence[int]) -> float:
    env = DialogEnv()
    return mean(play_episode(env, weights, s, random.Random(0)) for s in seeds)


def train(
    episodes: int,
    seed: int,
    rounds: int = 2,
    validation: int = 60,
    progress: Callable[[int], None] | None = None,
) -> dict[str, Any]:
    """Train; the policy file's content (weights, provenance, the training curve), the
    same for the same arguments (no clock in it)."""
    rng = random.Random(f"train:{seed}")
    imitation = np.asarray(imitation_weights(), dtype=np.float64)
    env = DialogEnv()
    validation_seeds = [rng.randrange(1 << 30) for _ in range(validation)]
    weights = imitation.copy()
    best_weights, best_score = imitation.copy(), validate(imitation.tolist(), validation_seeds)
    imitation_score = best_score
    if progress:
        progress(validation)
    curve: list[float] = []
    scores: list[float] = [round(best_score, 4)]
    chosen_round = 0
    per_round = [episodes // rounds + (i < episodes % rounds) for i in range(rounds)]
    for index, count in enumerate(per_round):
        samples = Samples()
        for _ in range(count):
            episode_seed = rng.randrange(1 << 30)
            curve.append(play_episode(env, weights.tolist(), episode_seed, rng, samples))
            if progress:
                progress(1)
        if not samples.rows:
            continue
        advantage = fit_advantage(samples)
        tried = []
        for margin in MARGINS:
            candidate = advantage + margin * imitation
            tried.append((validate(candidate.tolist(), validation_seeds), -margin, candidate))
            if progress:
                progress(validation)
        score, _, weights = max(tried, key=lambda t: (t[0], t[1]))
        scores.append(round(score, 4))
        if score > best_score + 1e-9:
            best_weights, best_score, chosen_round = weights.copy(), score, index + 1
    return {
        "slots": list(SLOTS),
        "q_size": Q_SIZE,
        "weights": [round(float(w), 8) for w in best_weights],
        "method": "approximate policy iteration: rollout advantages over best, linear",
        "seed": seed,
        "episodes": episodes,
        "rounds": rounds,
        "held_out": HELD_OUT,
        "games": [g for g, _ in TRAINING_GAMES],
        "turn_penalty": TURN_PENALTY,
        "validation_return": {"imitation": round(imitation_score, 4), "rounds": scores},
        "chosen_round": chosen_round,
        "curve": [round(r, 3) for r in curve],
    }


def steps_of(episodes: int, rounds: int = 2, validation: int = 60) -> int:
    """How many episodes `train` plays in all (branches aside), for a progress bar."""
    return episodes + validation * (rounds * len(MARGINS) + 1)
