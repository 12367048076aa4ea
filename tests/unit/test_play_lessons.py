"""The question a denied claim calls for names the belief behind the claim."""

from __future__ import annotations

from showme.clients.evaluation.sessions import PAPER_DEMONSTRATIONS, run_session
from showme.schema.acts import RequestInfo
from showme.schema.board import Board
from showme.schema.functions import Translate, WinProperty
from showme.schema.game import CONNECT4
from showme.schema.notation import format_board
from showme.service.dialog.lessons import claim_question


def test_each_kind_of_false_claim_gets_its_own_question() -> None:
    demo = run_session("connect4", "scripted", 0, script=PAPER_DEMONSTRATIONS).state
    empty = format_board(CONNECT4, Board.empty(CONNECT4))
    short = claim_question(demo, (1, 2, 3), empty)
    assert short is not None and isinstance(short.act, RequestInfo)
    assert short.act.functions == (WinProperty(feature="quantity"),)
    moved = claim_question(demo, (8, 9, 10, 11), empty)  # rule 1 one row up
    assert moved is not None and isinstance(moved.act, RequestInfo) and moved.act.visual
    assert moved.act.functions == (Translate(offset=(1, 0)),) and moved.act.rule == 1
    assert claim_question(demo, (0, 8, 16, 24), empty) is None  # no rule moves there
