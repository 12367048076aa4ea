"""Whether a question shows a board, asked lazily, is what its full denotation says.

`shows_a_board` stops at the first board; the judge here is the full denotation built by
`denote` (every board, then the rule the policy used before: some board, and not only the
demonstration itself unless the question is Permute alone). Every state of real sessions
(several games, the policies that ask different things, a noisy teacher) is asked about
every function and pair of functions, far more than any policy would ask.
"""

from __future__ import annotations

from itertools import combinations

import pytest

from showme.clients.evaluation.sessions import run_session
from showme.schema.acts import RequestInfo
from showme.schema.functions import (
    AddPiece,
    Function,
    Mirror,
    Permute,
    RemovePiece,
    ReplacePieces,
    Rotate,
    Spread,
    Translate,
    WinProperty,
)
from showme.service.knowledge.denotation import denote
from showme.service.knowledge.learner import LearnerState, evolve
from showme.service.knowledge.realize import realize
from showme.service.knowledge.showing import shows_a_board


def _groups(state: LearnerState) -> list[tuple[Function, ...]]:
    spec = state.spec
    shifts: list[Function] = [Permute(), Translate(), Rotate()]
    names = [*spec.property_features, "shared", "as_before"]
    groups: list[tuple[Function, ...]] = [(f,) for f in shifts]
    groups += [(WinProperty(feature=name),) for name in names]
    groups += [(ReplacePieces(feature=f.name),) for f in spec.piece_features()]
    groups += [(RemovePiece(),), (RemovePiece(position=0),), (Translate(offset=(0, 1)),)]
    groups += [(Rotate(angle=90),), (AddPiece(), Permute()), (Translate(), RemovePiece())]
    groups += list(combinations(shifts, 2))
    groups += [(Mirror(),), (Translate(), Mirror()), (Rotate(), Mirror())]
    groups += [(Spread(),), (Translate(), Spread()), (AddPiece(), Spread())]
    return groups


def _full_denotation_shows(state: LearnerState, act: RequestInfo, permute_alone: bool) -> bool:
    rule = state.rule(act.rule)
    boards = denote(state, act)[0]
    only_base = len(boards) == 1 and boards[0] == realize(state.spec, rule.base.pieces)
    return bool(boards) and (not only_base or permute_alone)


@pytest.mark.parametrize(
    ("game", "policy", "noise"),
    [
        ("connect4", "best", 0.0),
        ("connect4", "semi-random", 0.2),
        ("tictactoe", "best", 0.1),
        ("gobblet", "best", 0.0),
        ("quarto", "best", 0.0),
        ("quarto-squares", "best", 0.1),
        ("connect4-straight", "semi-random", 0.0),
    ],
)
def test_shows_a_board_agrees_with_the_full_denotation(
    game: str, policy: str, noise: float
) -> None:
    events = run_session(game, policy, 3, noise=noise, max_turns=25).events
    state = LearnerState()
    outcomes: list[bool] = []
    for event in events:
        state = evolve(state, event)
        rule = state.current_rule
        if rule is None:
            continue
        for functions in _groups(state):
            act = RequestInfo(player=rule.player, rule=rule.id, functions=functions)
            permute_alone = functions == (Permute(),)
            lazy = shows_a_board(state, act, other_than_base=not permute_alone)
            assert lazy == _full_denotation_shows(state, act, permute_alone), (game, act)
            outcomes.append(lazy)
    assert len(outcomes) > 50 and set(outcomes) == {True, False}  # both answers are met
