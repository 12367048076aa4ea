"""Who teaches what: each participant's condition and the order of the games they teach.

A pure function of the study (no clock, no global random): the same study file gives the
same plan on every machine, so `showme study serve` can be stopped and started again and
a participant keeps their condition. The condition is between participants (one per
person: the robot they teach behaves one way throughout); every participant teaches every
game of the study once, each to a learner of their own, in an order that is
counterbalanced too. docs/study.md says how each method balances.
"""

from __future__ import annotations

import random
from collections.abc import Sequence
from dataclasses import dataclass

from showme.clients.study.study_file import StudyFile


@dataclass(frozen=True)
class Plan:
    """One participant's part of the study."""

    participant: str
    condition: str
    games: tuple[str, ...]

    def learner(self, study: str, game_index: int) -> str:
        """The learner this participant teaches their `game_index`-th game to: theirs alone."""
        return f"{study}-{self.participant}-{game_index + 1}"


def participant_ids(count: int) -> tuple[str, ...]:
    """`p01`, `p02`, ...: zero-padded so that they sort as they are numbered."""
    width = max(2, len(str(count)))
    return tuple(f"p{n:0{width}d}" for n in range(1, count + 1))


def balanced_orders(n: int) -> tuple[tuple[int, ...], ...]:
    """The rows of a balanced Latin square (Williams design) over `n` items: every item in
    every position equally often, and every item directly after every other equally often.
    For an odd `n` that takes the square and its mirror, 2n rows."""
    if n == 1:
        return ((0,),)
    first = [0] + [(j + 1) // 2 if j % 2 else n - j // 2 for j in range(1, n)]
    rows = [tuple((item + shift) % n for item in first) for shift in range(n)]
    if n % 2:
        rows += [row[::-1] for row in rows]
    return tuple(rows)


def counterbalanced(
    participants: int, conditions: Sequence[str], games: Sequence[str]
) -> tuple[Plan, ...]:
    """Conditions in turn (participant k gets condition k mod C), and each condition's
    participants go through the game orders of a balanced Latin square in turn: every
    C x (number of orders) participants make one full rotation."""
    orders = balanced_orders(len(games))
    return tuple(
        Plan(
            participant=pid,
            condition=conditions[k % len(conditions)],
            games=tuple(games[i] for i in orders[(k // len(conditions)) % len(orders)]),
        )
        for k, pid in enumerate(participant_ids(participants))
    )


def randomised(
    participants: int, conditions: Sequence[str], games: Sequence[str], seed: int
) -> tuple[Plan, ...]:
    """Conditions shuffled in blocks of C (so group sizes differ by one at most) and each
    participant's game order shuffled, all drawn from one generator seeded by `seed`."""
    rng = random.Random(seed)
    drawn: list[str] = []
    while len(drawn) < participants:
        block = list(conditions)
        rng.shuffle(block)
        drawn += block
    return tuple(
        Plan(participant=pid, condition=condition, games=tuple(rng.sample(list(games), len(games))))
        for pid, condition in zip(participant_ids(participants), drawn, strict=False)
    )


def assign(study: StudyFile) -> tuple[Plan, ...]:
    """Every participant's plan, by the study's assignment method."""
    conditions = [c.name for c in study.conditions]
    if study.assignment.method == "counterbalanced":
        return counterbalanced(study.participants, conditions, study.games)
    seed = study.assignment.seed
    assert seed is not None  # the model refuses random assignment without a seed
    return randomised(study.participants, conditions, study.games, seed)


def full_rotation(study: StudyFile) -> int:
    """How many participants one full counterbalanced rotation takes."""
    return len(study.conditions) * len(balanced_orders(len(study.games)))
