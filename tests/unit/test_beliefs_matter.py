"""Every belief matters: flipping quantity, other player, a longer line or order changes
what the robot recognises as a win, or the play sequences of its tree."""

from dataclasses import replace

from showme.clients.evaluation.sessions import run_session
from showme.schema.events import BeliefValue
from showme.schema.game import game_spec
from showme.service.knowledge.learner import LearnerState
from showme.service.knowledge.rules import recognises_board
from showme.service.knowledge.tree import knowledge_tree

YES = BeliefValue(p=1.0, confidence=1.0, yes=1)
NO = BeliefValue(p=0.0, confidence=1.0, no=1)


def _learned(game: str = "connect4") -> LearnerState:
    state = run_session(game, "best", 1).state
    assert state.rules
    return state


def _with(state: LearnerState, component: str, position: str, value: BeliefValue) -> LearnerState:
    rules = tuple(r.with_belief(component, position, value) for r in state.rules)
    return replace(state, rules=rules)


def _row_of_four_at_bottom() -> dict[int, str]:
    return {1: "Y", 2: "Y", 3: "Y", 4: "Y"}


def test_quantity_denied_lets_one_piece_fewer_win() -> None:
    state = _learned()
    three = {1: "Y", 2: "Y", 3: "Y"}
    matters = _with(state, "property", "quantity", YES)
    does_not = _with(state, "property", "quantity", NO)
    assert not recognises_board(three, matters.recognised())
    assert recognises_board(three, does_not.recognised())


def test_other_player_denied_makes_their_piece_at_an_end_spoil_the_win() -> None:
    state = _learned()
    capped = {**_row_of_four_at_bottom(), 5: "R"}
    no_effect = _with(state, "other_player", "no_effect", YES)
    spoils = _with(state, "other_player", "no_effect", NO)
    assert recognises_board(capped, no_effect.recognised())
    assert not recognises_board(capped, spoils.recognised())
    assert recognises_board(_row_of_four_at_bottom(), spoils.recognised())


def test_longer_denied_makes_five_no_win() -> None:
    state = _learned()
    five = {**_row_of_four_at_bottom(), 5: "Y"}
    at_least = _with(state, "property", "longer", YES)
    exactly = _with(state, "property", "longer", NO)
    assert recognises_board(five, at_least.recognised())
    assert not recognises_board(five, exactly.recognised())
    assert recognises_board(_row_of_four_at_bottom(), exactly.recognised())


def test_order_belief_changes_the_play_sequences_of_the_tree() -> None:
    state = _learned()
    any_order = knowledge_tree(_with(state, "permute", "any_order", YES))
    as_shown = knowledge_tree(_with(state, "permute", "any_order", NO))
    spec = game_spec("connect4")
    orders = {
        b["shape"]: b["orders"] for b in any_order["root"]["branches"] if b["kind"] == "abstract"
    }
    assert orders["horizontal line of 4"] == 24
    assert orders["vertical line of 4"] == 1  # gravity: bottom-up only
    assert all(b["orders"] == 1 for b in as_shown["root"]["branches"])
    assert spec.gravity
