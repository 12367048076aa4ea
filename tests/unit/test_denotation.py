"""Each function of Tables 2-4 denotes the boards it should, and only legal ones."""

from dataclasses import replace

from showme.schema.acts import RequestInfo, RequestOtherPlayer
from showme.schema.board import board_problems
from showme.schema.events import BeliefValue
from showme.schema.functions import (
    AddPiece,
    Permute,
    RemovePiece,
    ReplacePieces,
    Rotate,
    Translate,
    WinProperty,
)
from showme.schema.game import CONNECT4, GOBBLET, QUARTO
from showme.service.knowledge.denotation import denote
from showme.service.knowledge.geometry import pattern_from
from showme.service.knowledge.learner import LearnerState
from showme.service.knowledge.rules import Rule, recognises_board


def _state(game: str, pieces: list[tuple[int, str]]) -> LearnerState:
    rule = Rule(id=1, player=1, base=pattern_from(pieces))
    return LearnerState(game=game, rules=(rule,))


def _ask(state: LearnerState, *functions, visual: bool = False):  # type: ignore[no-untyped-def]
    act = RequestInfo(
        rule=1, functions=functions, visual=visual, win_value=True if visual else None
    )
    return denote(state, act)


ROW = [(1, "Y"), (2, "Y"), (3, "Y"), (4, "Y")]
VERTICAL = [(6, "Y"), (13, "Y"), (20, "Y"), (27, "Y")]


def test_permute_shows_the_base_itself() -> None:
    boards, claim = _ask(_state("connect4", ROW), Permute())
    assert len(boards) == 1 and claim == "all"
    tops = boards[0].tops()
    assert {c for c, p in tops.items() if p == "Y"} == {1, 2, 3, 4}
    # a position of play: yellow moved first and last, so red has one disc fewer
    assert sum(p == "R" for p in tops.values()) == 3


def test_translate_all_and_rotate_all_denote_every_valid_move() -> None:
    boards, _ = _ask(_state("connect4", ROW), Translate())
    assert len(boards) == 24
    boards, _ = _ask(_state("connect4", VERTICAL), Rotate())
    assert len(boards) == 3  # itself, anti-diagonal, horizontal
    for board in boards:
        assert board_problems(CONNECT4, board) == []


def test_remove_piece_claims_no_win_and_fills_holes() -> None:
    boards, claim = _ask(_state("connect4", VERTICAL), WinProperty(feature="quantity"))
    assert claim == "none" and len(boards) == 4
    assert all(sum(p == "Y" for p in b.tops().values()) == 3 for b in boards)
    assert all(board_problems(CONNECT4, b) == [] for b in boards)
    single, claim = _ask(_state("connect4", VERTICAL), RemovePiece(position=20), visual=True)
    assert claim == "all" and len(single) == 1 and single[0].top(20) == "R"


def test_other_player_adds_one_opposing_piece_elsewhere() -> None:
    """Elsewhere: a win once made ends the game, so no board covers one of its pieces."""
    boards, claim = denote(_state("connect4", ROW), RequestOtherPlayer(rule=1))
    assert claim == "all" and len(boards) == 7  # one per column
    # positions of play with the added disc: yellow, first and last to move, one ahead
    assert all(
        sum(p == "Y" for p in b.tops().values()) - sum(p == "R" for p in b.tops().values()) == 1
        for b in boards
    )
    gobblet = _state("gobblet", [(0, "B1"), (1, "B2"), (2, "B3")])
    boards, _ = denote(gobblet, RequestOtherPlayer(rule=1))
    covering = [b for b in boards if any(len(s) == 2 for s in b.cells)]
    assert boards and not covering and all(board_problems(GOBBLET, b) == [] for b in boards)
    assert len(boards) == 5 * 3  # five cells left empty by the filler, three sizes of orange
    on_top, _ = _ask(_state("connect4", ROW), AddPiece(position=9), visual=True)
    assert len(on_top) == 1 and on_top[0].top(9) == "R"  # row 1 above a yellow disc
    floating, _ = _ask(_state("connect4", ROW), AddPiece(position=14), visual=True)
    assert floating == ()  # row 2 of an empty column would float


def test_feature_questions_vary_the_feature_and_keep_pieces_distinct() -> None:
    quarto = _state("quarto", [(0, "TDRF"), (1, "TLQH"), (2, "TDQH"), (3, "TLRF")])
    boards, claim = _ask(quarto, WinProperty(feature="height"))
    assert claim == "not_all" and boards
    for board in boards:
        assert board_problems(QUARTO, board) == []
    swapped, claim = _ask(quarto, ReplacePieces(feature="height"))
    assert claim == "all" and len(swapped) == 1
    assert {p[0] for p in swapped[0].tops().values()} == {"S"}


def test_win_predicate_is_the_union_of_extensions() -> None:
    state = _state("connect4", ROW)
    rule = state.rules[0].with_belief("translate", "All", BeliefValue(p=1.0, confidence=1.0))
    state = replace(state, rules=(rule,))
    patterns = state.recognised()
    assert len(patterns) == 24
    boards, _ = _ask(state, Translate())
    assert all(recognises_board(b.tops(), patterns) for b in boards)
    vertical_board = _ask(_state("connect4", VERTICAL), Permute())[0][0]
    assert not recognises_board(vertical_board.tops(), patterns)
