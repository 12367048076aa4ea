"""Realistic-sized exchanges for the benchmark and the store tests.

Until the learning core produces real ones, an exchange is what the core will write for
one turn: a `TurnExchanged` (a RequestInfo about a Connect Four board, the teacher's
Affirm or Negate, the board shown) and one `BeliefUpdated` per belief component touched.
`fold_beliefs` is a stand-in for `evolve`: it keeps the latest value of every belief
position, which is the shape (not the logic) of the real learner state.
"""

from __future__ import annotations

import random
from typing import Any

from showme.schema.acts import Affirm, Negate, RequestInfo
from showme.schema.board import Board
from showme.schema.events import (
    BeliefUpdated,
    BeliefValue,
    Event,
    SessionStarted,
    SpokenAct,
    TurnExchanged,
)
from showme.schema.functions import Rotate, Translate
from showme.schema.game import CONNECT4
from showme.schema.notation import format_board

COMPONENTS = ("P_Translate", "P_Rotate", "P_Permute", "P_OtherPlayer")
BeliefState = dict[str, Any]


def session_started(session_id: str, learner: str = "bench") -> SessionStarted:
    return SessionStarted(
        session_id=session_id, learner=learner, game="connect4", policy="semi-random", seed=7
    )


def exchange(session_id: str, turn: int, rng: random.Random, updates: int = 4) -> list[Event]:
    """One turn exchange: the question and answer, then `updates` belief updates."""
    column = rng.randrange(CONNECT4.cols)
    board = Board.from_pieces(CONNECT4, [(column + 7 * row, "Y") for row in range(4)])
    act = RequestInfo(rule=1, functions=(Translate(), Rotate(angle=90)), win_value=True)
    yes = rng.random() < 0.6
    answer = Affirm() if yes else Negate()
    exchanged = TurnExchanged(
        session_id=session_id,
        turn=turn,
        agent=SpokenAct(act=act, formal=act.formal(), nl="Is this still a win if I move it?"),
        teacher=SpokenAct(act=answer, formal=answer.formal(), nl="yes" if yes else "no"),
        boards=(format_board(CONNECT4, board),),
        timings={"question_s": 0.004, "answer_s": rng.uniform(0.5, 9.0)},
    )
    events: list[Event] = [exchanged]
    for component in COMPONENTS[:updates]:
        before = rng.random()
        after = BeliefValue(p=min(1.0, before + 0.3) if yes else before * 0.5, yes=turn)
        events.append(
            BeliefUpdated(
                session_id=session_id,
                turn=turn,
                rule=1,
                component=component,
                position="All",
                before=BeliefValue(p=before),
                after=after,
            )
        )
    return events


def fold_beliefs(state: BeliefState, event: Event) -> BeliefState:
    """The stand-in fold: latest belief per (rule, component, position), turns counted."""
    if isinstance(event, BeliefUpdated):
        key = f"{event.rule}/{event.component}/{event.position}"
        return {**state, "beliefs": {**state["beliefs"], key: event.after.p}}
    if isinstance(event, TurnExchanged):
        return {**state, "turns": state["turns"] + 1}
    return state


def initial_beliefs() -> BeliefState:
    return {"turns": 0, "beliefs": {}}
