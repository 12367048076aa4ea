import pytest

from showme.clients.evaluation.evaluate import evaluate
from showme.clients.evaluation.measure import knowledge_report
from showme.clients.evaluation.sessions import run_session
from showme.service.knowledge.report import belief_report


@pytest.mark.slow
def test_best_learns_connect_four_fully_in_eight_exchanges() -> None:
    """Six verbal exchanges, then two pictures that check what one answer settled (the
    line turned and moved; the line made longer with the other player's piece elsewhere,
    `verification`)."""
    row = evaluate("connect4", "best", 100, seed=1)
    assert row["full_knowledge_rate"] == 1.0
    assert row["turns_mean"] <= 8


@pytest.mark.slow
@pytest.mark.parametrize(("game", "episodes"), [("tictactoe", 20), ("gobblet", 20), ("quarto", 3)])
def test_best_learns_every_game_fully(game: str, episodes: int) -> None:
    row = evaluate(game, "best", episodes, seed=7)
    assert row["full_knowledge_rate"] == 1.0


@pytest.mark.slow
def test_baselines_are_worse_than_best() -> None:
    best = evaluate("connect4", "best", 20, seed=3)
    semi = evaluate("connect4", "semi-random", 20, seed=3)
    visual = evaluate("connect4", "visual", 20, seed=3)
    assert semi["turns_mean"] > best["turns_mean"]
    assert visual["full_knowledge_rate"] == 0.0  # order cannot be shown in a picture
    assert visual["coverage_mean"] < 1.0


@pytest.mark.slow
def test_same_seed_same_session() -> None:
    one = run_session("connect4", "semi-random", 11)
    two = run_session("connect4", "semi-random", 11)

    def strip(result):  # type: ignore[no-untyped-def]
        return [e.model_dump(exclude={"timings"}) for e in result.events]

    assert strip(one) == strip(two)


@pytest.mark.slow
def test_a_teacher_who_contradicts_themselves_shows_as_a_conflict() -> None:
    """With P_u = 0.4 one answer does not settle a belief, so the robot asks again; a noisy
    teacher then says the opposite, and the beliefs record both answers."""
    conflicts = 0
    for seed in range(20):
        result = run_session("connect4", "semi-random", seed, noise=0.3, p_u=0.4, max_turns=40)
        report = knowledge_report(result.state)
        assert 0.0 <= report["precision"] <= 1.0
        conflicts += sum(len(r["conflicts"]) for r in belief_report(result.state))
    assert conflicts > 0
