"""Belief vectors and their updates (eq. 1-3 of the paper, docs/design.md section 3).

A rule's belief vector is the concatenation of components (eq. 1): coordinate, permute,
translate, rotate, other_player, property. Each component maps positions (a cell, `All`,
an angle, a feature) to a `BeliefValue`: `p`, the probability that the position holds,
updated by eq. 2 on a positive answer and by the generic negative rule
`p_t = p_{t-1} (1 - P_u)` on a negative one (printed eq. 3 equals it at P_u = 1 and would
raise a belief on a denial otherwise); `confidence`, the mass no longer on `None`, so a
denial can be told apart from never having asked. `yes` and `no` count the answers, which
is how a teacher contradicting themselves shows up as a conflict instead of a crash.
"""

from __future__ import annotations

from showme.schema.events import BeliefValue

COMPONENTS = ("property", "permute", "translate", "rotate", "other_player", "coordinate")
THRESHOLD = 0.5


def positive(value: BeliefValue, p_u: float) -> BeliefValue:
    return BeliefValue(
        p=1 - (1 - value.p) * (1 - p_u),
        confidence=1 - (1 - value.confidence) * (1 - p_u),
        yes=value.yes + 1,
        no=value.no,
    )


def negative(value: BeliefValue, p_u: float) -> BeliefValue:
    return BeliefValue(
        p=value.p * (1 - p_u),
        confidence=1 - (1 - value.confidence) * (1 - p_u),
        yes=value.yes,
        no=value.no + 1,
    )


def update(value: BeliefValue, answer: bool, p_u: float) -> BeliefValue:
    return positive(value, p_u) if answer else negative(value, p_u)


def believed(value: BeliefValue | None) -> bool:
    return value is not None and value.p >= THRESHOLD


def denied(value: BeliefValue | None) -> bool:
    return value is not None and value.confidence >= THRESHOLD and value.p < THRESHOLD


def resolved(value: BeliefValue | None) -> bool:
    return value is not None and value.confidence >= THRESHOLD


def conflicting(value: BeliefValue) -> bool:
    return value.yes > 0 and value.no > 0
