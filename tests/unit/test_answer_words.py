"""The answers a person picks mean what the question's words ask.

Each case is a sentence and the answer a person who knows the rules of Connect Four gives
to it in plain words; the test checks that picking that answer tells the robot the truth
about the claim (`Question.claim`), which the person never sees."""

from __future__ import annotations

import pytest

from showme.schema.acts import Affirm, Inform, Negate, Question, RequestInfo, RequestOtherPlayer
from showme.schema.functions import Permute, RemovePiece, Translate, WinProperty
from showme.schema.game import game_spec
from showme.service.dialog.nl import choices, robot_says, teacher_says

SPEC = game_spec("connect4")

# (act, claim the robot makes, the person's word, whether that claim is true in Connect Four)
CASES = [
    # "Does it matter in which order ...?" -- "No, any sequence ends up in a win" (the paper)
    (RequestInfo(rule=1, functions=(Permute(),)), "all", "no", True),
    # "If the other player has discs elsewhere ..., do my four discs still win?": yes
    (RequestOtherPlayer(rule=1), "all", "yes", True),
    # "Do I need every one of these discs to win?" -- yes, four are needed
    (RequestInfo(rule=1, functions=(WinProperty(feature="quantity"),)), "none", "yes", True),
    # "Does the shape my discs make matter?" -- yes
    (RequestInfo(rule=1, functions=(WinProperty(feature="pattern"),)), "none", "yes", True),
    # "Do my four discs still win in any row and any column ...?" -- yes, for a row
    (RequestInfo(rule=1, functions=(Translate(),)), "all", "yes", True),
    # "If I take one of these away, do I still win?" -- no (claim: none of them is a win)
    (RequestInfo(rule=1, functions=(RemovePiece(),)), "none", "no", True),
]


@pytest.mark.parametrize(("act", "claim", "word", "claim_true"), CASES)
def test_the_persons_word_tells_the_truth(act, claim, word, claim_true) -> None:  # type: ignore[no-untyped-def]
    question = Question(act=act, claim=claim)
    picked = next(c for c in choices(SPEC, question) if c.word == word)
    assert picked.affirms == claim_true
    assert picked.says.lower().startswith(word)


def test_the_transcript_says_the_answer_as_the_words_mean_it() -> None:
    order = Question(act=RequestInfo(rule=1, functions=(Permute(),)), claim="all")
    assert teacher_says(SPEC, order, Inform(value=True)).startswith("No")
    assert teacher_says(SPEC, order, Negate()).startswith("Yes")
    quantity = Question(act=RequestInfo(rule=1, functions=(WinProperty(feature="quantity"),)))
    assert "need" in robot_says(SPEC, quantity.act)
    assert teacher_says(SPEC, quantity.model_copy(update={"claim": "none"}), Affirm()).startswith(
        "Yes"
    )


def test_only_yes_no_questions_have_choices() -> None:
    from showme.schema.acts import Finish, RequestNewWinCondition, Start

    for act in (Start(), Finish(), RequestNewWinCondition()):
        assert choices(SPEC, Question(act=act)) == ()
