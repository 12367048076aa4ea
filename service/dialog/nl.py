"""Natural-language templates for every act, robot side and teacher side.

Sentences are built from the act's structure (its functions, player and win value), so a
new combination of functions gets a sentence without a new template: each function's
clause, and the words of a question it leads, are its kind's (`service/kinds/`). The
wording is ours; the paper's example only shows the kind of sentence meant.
"""

from __future__ import annotations

from dataclasses import replace

from showme.schema.acts import (
    AnswerChoice,
    Finish,
    Inform,
    Negate,
    Question,
    RequestInfo,
    RequestNewWinCondition,
    RequestOtherPlayer,
    RobotAct,
    Start,
    TeacherAct,
    TeacherFinish,
    TeacherStart,
    answer_value,
)
from showme.schema.game import GameSpec
from showme.service.kinds.registry import kind_of
from showme.service.kinds.words import Sentence, mine

__all__ = ["Sentence"]


_STILL_WINS = ("Yes, that is still a win.", "No, that is no win.")


def _request_info(spec: GameSpec, act: RequestInfo, count: int | None) -> Sentence:
    player = spec.player(act.player).name
    if act.visual:
        return Sentence(
            f"Is this a win for {player}?",
            "Yes, that is a win.",
            "No, that is not a win.",
            yes_means_win=True,
        )
    first, moving = act.functions[0], mine(spec, count)
    own = kind_of(first).sentence(spec, first, moving, len(act.functions) == 1)
    if own is not None:
        return own
    # What moves is named once, then "them": "If I move my four discs ... and turn them".
    said = list[str]()
    for f in act.functions:
        clause = kind_of(f).clause(spec, f, moving)
        if any(moving in before for before in said):
            clause = kind_of(f).joined(clause.replace(moving, "them"))
        said.append(clause)
    clauses = " and ".join(said)
    if act.win_value is True:
        return Sentence(f"If {clauses}, I still win, right?", "Yes!", "No.", yes_means_win=True)
    return Sentence(f"If {clauses}, do I still win?", *_STILL_WINS, yes_means_win=True)


def _other_player(spec: GameSpec, count: int | None) -> Sentence:
    return Sentence(
        f"If the other player has {spec.piece_word}s elsewhere on the board, "
        f"do {mine(spec, count)} still win?",
        "Yes, they have no effect on it.",
        "No, they can spoil it.",
        yes_means_win=True,
    )


def sentence(spec: GameSpec, act: RobotAct, count: int | None = None) -> Sentence | None:
    """The words of a yes/no question; None for the acts that are not one. `count`: how
    many pieces the rule asked about has, so the words name what moves ("my four discs")."""
    if isinstance(act, RequestInfo):
        return _of_player(spec, act.player, _request_info(spec, act, count))
    if isinstance(act, RequestOtherPlayer):
        return _of_player(spec, act.player, _other_player(spec, count))
    return None


def _of_player(spec: GameSpec, player: int, words: Sentence) -> Sentence:
    """The words about a rule of the second player's (a red four shown): the robot still
    moves the pieces, but the pieces and the win are red's, not "my" and "I"."""
    if player == spec.players[0].id or spec.owner_feature is None:
        return words
    name = spec.player(player).name
    text = (
        words.text.replace("do I still win", f"does {name} still win")
        .replace("I still win, right", f"{name} still wins, right")
        .replace("Do I need", f"Does {name} need")
        .replace("my ", f"{name}'s ")
    )
    return replace(words, text=text)


def choices(spec: GameSpec, question: Question) -> tuple[AnswerChoice, ...]:
    """The two answers a person picks from, yes first, each saying whether it affirms the
    claim: "yes" affirms exactly when what it says of the boards is what the claim says
    (`Sentence.yes_means_win` against a claim of "all"). Empty for a question that is no
    yes/no question (Start, Finish, a request for a demonstration)."""
    words = sentence(spec, question.act)
    if words is None:
        return ()
    yes_affirms = words.yes_means_win == (question.claim == "all")
    return (
        AnswerChoice(word="yes", says=words.yes_says, affirms=yes_affirms),
        AnswerChoice(word="no", says=words.no_says, affirms=not yes_affirms),
    )


def robot_says(
    spec: GameSpec,
    act: RobotAct,
    first_rule: bool = True,
    count: int | None = None,
    doubted: str | None = None,
) -> str:
    """The robot's words; `count`, the pieces of the rule a question is about; `doubted`,
    why "there is no other way to win", heard once, is asked again ("contradicted" or
    "narrow", `LearnerState.doubted_no_more`): the robot says that it asks again, and why."""
    if isinstance(act, Start):
        return f"Hello! Would you teach me how to play {spec.title}?"
    if isinstance(act, Finish):
        return "I think I know enough to play now. Thank you, goodbye!"
    if isinstance(act, RequestNewWinCondition):
        if doubted:
            why = (
                "you answered yes and no to the same thing"
                if doubted == "contradicted"
                else "some of what I learned holds only where you showed it"
            )
            return (
                f"You said there is no other way to win, but {why}, so I ask once more: "
                "is there another way to win? If there is, could you show me?"
            )
        return (
            "Could you show me a way to win?"
            if first_rule
            else "Could you show me another way to win?"
        )
    words = sentence(spec, act, count)
    assert words is not None  # every other act is a yes/no question
    return words.text


def teacher_says(spec: GameSpec, question: Question, act: TeacherAct) -> str:
    """The teacher's answer in words: for a yes/no question, the choice whose meaning
    (`choices`) the act has, so a transcript reads as the person meant it."""
    asked = question.act
    if isinstance(act, TeacherStart):
        return "Hi! Yes, gladly."
    if isinstance(act, TeacherFinish):
        return "Bye!"
    if isinstance(act, Inform) and act.demonstration is not None:
        cells = ", ".join(str(c) for c in act.demonstration.pattern)
        return f"Here is one: I put {spec.piece_word}s on cells {cells}. I am done."
    if isinstance(act, Negate) and isinstance(asked, RequestNewWinCondition):
        return "You already know every way to win."
    value = answer_value(act)
    if value is not None and not isinstance(asked, Start | Finish):
        for choice in choices(spec, question):
            if choice.affirms == value:
                return choice.says
    return "..."
