"""`tools/learn_table.py --compare`: a row's verdict by its means, and seed by seed how
many sessions of one policy end knowing less, or more, than the other's on the same seed."""

from statistics import mean
from typing import Any

from learn_table import seed_by_seed, sign_test, verdict

from showme.clients.evaluation.evaluate import evaluate


def _row(episodes: list[tuple[int, int, float, float]]) -> dict[str, Any]:
    per = [
        {"seed": s, "turns": t, "coverage": c, "precision": p, "full_knowledge": c == p == 1.0}
        for s, t, c, p in episodes
    ]
    return {
        "turns_mean": mean(e["turns"] for e in per),
        "coverage_mean": mean(e["coverage"] for e in per),
        "precision_mean": mean(e["precision"] for e in per),
        "full_knowledge_rate": mean(float(e["full_knowledge"]) for e in per),
        "per_episode": per,
    }


def test_a_trade_of_seeds_shows_beside_the_verdict_of_the_means() -> None:
    """A's means are B's knowledge (coverage, precision 0.95, full 0.5 on both sides) in
    fewer turns: a `better` row. Seed by seed it is a trade: seeds 2 and 4 know less
    (precision, coverage), seed 3 more."""
    a = _row([(1, 8, 1.0, 1.0), (2, 8, 1.0, 0.9), (3, 8, 1.0, 1.0), (4, 8, 0.8, 0.9)])
    b = _row([(1, 9, 1.0, 1.0), (2, 9, 1.0, 1.0), (3, 9, 0.9, 0.9), (4, 9, 0.9, 0.9)])
    assert verdict(a, b) == "better"
    assert seed_by_seed(a, b) == "2 / 1 (p 1)"
    assert seed_by_seed(b, a) == "1 / 2 (p 1)"
    assert seed_by_seed(a, a) == "0 / 0"
    del a["per_episode"]
    assert seed_by_seed(a, b) == ""  # a row written before the per-episode record


def test_the_per_episode_record_is_what_the_means_are_made_of() -> None:
    row = evaluate("tictactoe", "best", 4, seed=5, noise=0.2)
    per = row["per_episode"]
    assert [e["seed"] for e in per] == [5, 6, 7, 8]
    assert mean(e["turns"] for e in per) == row["turns_mean"]
    assert mean(e["precision"] for e in per) == row["precision_mean"]
    assert sum(e["full_knowledge"] for e in per) / 4 == row["full_knowledge_rate"]


def test_the_sign_test_is_the_binomial_tail() -> None:
    """Worked by hand: 0 against 5 is 2 x (1/2)^5; 1 against 9 is 2 x 11/1024; an even
    split, or none, is no evidence either way."""
    assert sign_test(0, 5) == 2 / 32
    assert sign_test(9, 1) == 2 * 11 / 1024
    assert sign_test(3, 3) == sign_test(0, 0) == 1.0
    assert sign_test(59, 20) < 1e-4  # 59 seeds knowing less, 20 more: far from chance
