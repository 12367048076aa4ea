from showme.clients.simulated.sessions import PAPER_DEMONSTRATIONS, run_session
from showme.schema.events import BeliefUpdated, BeliefValue, TurnExchanged
from showme.service.dialog.replay import check_log
from showme.service.knowledge.learner import replay
from showme.service.knowledge.snapshot import state_from_json, state_to_json
from showme.service.sessions.policy_file import shipped_policies


def test_a_fresh_log_replays_without_divergence() -> None:
    for game, policy in [
        ("connect4", "scripted"),
        ("gobblet", "best"),
        ("tictactoe", "semi-random"),
    ]:
        script = PAPER_DEMONSTRATIONS if policy == "scripted" else ()
        result = run_session(game, policy, 5, script=script)
        assert check_log(result.events, shipped_policies()) is None


def test_a_changed_question_is_the_first_divergence() -> None:
    events = list(run_session("connect4", "scripted", 0, script=PAPER_DEMONSTRATIONS).events)
    index = next(i for i, e in enumerate(events) if isinstance(e, TurnExchanged) and e.turn == 3)
    exchange = events[index]
    assert isinstance(exchange, TurnExchanged)
    swapped = exchange.agent.model_copy(update={"act": events[1].agent.act})  # type: ignore[union-attr]
    events[index] = exchange.model_copy(update={"agent": swapped})
    divergence = check_log(events, shipped_policies())
    assert divergence is not None and divergence.turn == 3
    assert "Translate(All)" in divergence.got


def test_a_tampered_belief_is_caught() -> None:
    events = list(run_session("connect4", "best", 2).events)
    index = next(
        i
        for i, e in enumerate(events)
        if isinstance(e, BeliefUpdated) and e.component == "translate"
    )
    event = events[index]
    assert isinstance(event, BeliefUpdated)
    events[index] = event.model_copy(update={"after": BeliefValue(p=0.25, confidence=1.0, yes=1)})
    divergence = check_log(events, shipped_policies())
    assert divergence is not None and "translate[All]" in divergence.expected


def test_snapshot_plus_rest_equals_full_fold() -> None:
    events = run_session("quarto", "best", 3, max_turns=20).events
    full = replay(events)
    for cut in (1, len(events) // 3, len(events) - 1):
        snapshot = state_to_json(replay(events[:cut]))
        resumed = replay(events[cut:], state_from_json(snapshot))
        assert resumed == full
