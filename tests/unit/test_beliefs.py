import pytest

from showme.schema.events import BeliefValue
from showme.service.knowledge.beliefs import (
    believed,
    conflicting,
    denied,
    negative,
    positive,
    update,
)


def test_positive_answer_follows_equation_2() -> None:
    start = BeliefValue(p=0.3)
    assert positive(start, 0.5).p == pytest.approx(1 - (1 - 0.3) * (1 - 0.5))
    assert positive(BeliefValue(), 1.0).p == 1.0


def test_negative_answer_lowers_the_belief_never_raises_it() -> None:
    for prior in (0.0, 0.2, 0.8, 1.0):
        for p_u in (0.1, 0.7, 1.0):
            after = negative(BeliefValue(p=prior), p_u)
            assert after.p == pytest.approx(prior * (1 - p_u))
            assert after.p <= prior
    # at the paper's P_u = 1 the generic rule and printed eq. (3) agree: both give 0
    assert negative(BeliefValue(p=0.4), 1.0).p == (1 - 0.4) * (1 - 1.0)


def test_confidence_tells_a_denial_from_never_asking() -> None:
    never = BeliefValue()
    denial = update(never, False, 1.0)
    assert never.p == denial.p == 0.0
    assert denied(denial) and not denied(never)
    assert believed(update(never, True, 0.6))


def test_contradiction_is_recorded_not_fatal() -> None:
    value = update(update(BeliefValue(), True, 1.0), False, 1.0)
    assert conflicting(value) and value.yes == 1 and value.no == 1
