"""Natural-language templates for every act, robot side and teacher side.

Sentences are built from the act's structure (its functions, player and win value), so a
new combination of functions gets a sentence without a new template. The wording is ours;
the paper's example only shows the kind of sentence meant.
"""

from __future__ import annotations

from dataclasses import dataclass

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
from showme.schema.functions import (
    AddPiece,
    Function,
    Permute,
    RemovePiece,
    ReplacePieces,
    Rotate,
    Translate,
    WinProperty,
)
from showme.schema.game import GameSpec


def _clause(spec: GameSpec, f: Function) -> str:
    pieces = spec.piece_word + "s"
    if isinstance(f, Permute):
        if spec.owner_feature is None:
            return f"the {pieces} are placed in any order"
        return f"I place my {pieces} in any order"
    if isinstance(f, Translate):
        if f.offset is None:
            return "I move it to any row and column where it fits"
        return f"I shift it by {f.offset[0]} row(s) and {f.offset[1]} column(s)"
    if isinstance(f, Rotate):
        if f.angle is None:
            return "I turn it to every angle that fits on the board"
        return f"I turn it by {f.angle} degrees"
    if isinstance(f, AddPiece):
        if spec.owner_feature is None:  # shared pieces: nobody's own
            return "another piece is added anywhere" if f.position is None else "one is added there"
        if f.position is None:
            return f"you add one of your {pieces} anywhere"
        return "you add one there"
    if isinstance(f, RemovePiece):
        return "I take one of these away"
    if isinstance(f, ReplacePieces):
        return f"all these pieces had another {f.feature}, the same for all"
    return f"the {f.feature} changes"


@dataclass(frozen=True)
class Sentence:
    """A yes/no question in words, and what its natural answers say.

    `yes_means_win`: a plain "yes" to these words says that the boards the question is about
    are wins ("do I still win?"); False where "yes" says that something *matters*, i.e. that
    some of those boards are not ("does the order matter?"). With the question's claim this
    fixes which answer affirms it (`choices`), for every kind alike."""

    text: str
    yes_says: str
    no_says: str
    yes_means_win: bool


def _property_sentence(spec: GameSpec, feature: str) -> Sentence:
    pieces = spec.piece_word + "s"
    if feature == "quantity":
        # Asked as a need, not as a cause: "is it a win because of the number?" can be
        # answered "no, because of the shape" by someone who agrees that all are needed.
        return Sentence(
            f"Do I need every one of these {pieces} to win?",
            "Yes, every one of them is needed.",
            f"No, fewer {pieces} would win too.",
            yes_means_win=False,
        )
    if feature == "pattern":
        return Sentence(
            f"Does the shape my {pieces} make matter for this win?",
            "Yes, the shape matters.",
            f"No, these {pieces} win however they are placed.",
            yes_means_win=False,
        )
    if feature == "as_before":
        return Sentence(
            f"Do the {pieces}' features count here as they did in my first way to win: "
            "what they share matters, the rest does not?",
            "Yes, just as before.",
            "No, not here.",
            yes_means_win=True,
        )
    if feature == "shared":
        return Sentence(
            f"If my {pieces} shared another feature instead, the same for all of them, "
            "would it still be a win?",
            "Yes, sharing another feature wins too.",
            "No, it has to be this one.",
            yes_means_win=True,
        )
    if feature == "longer":
        return Sentence(
            f"If I make the line longer with one more of my {pieces}, is it still a win?",
            "Yes, a longer line wins too.",
            "No, then it is no win.",
            yes_means_win=True,
        )
    return Sentence(
        f"Does the {feature} of the {pieces} matter for this win?",
        f"Yes, the {feature} matters.",
        f"No, the {feature} does not matter.",
        yes_means_win=False,
    )


_STILL_WINS = ("Yes, that is still a win.", "No, that is no win.")


def _request_info(spec: GameSpec, act: RequestInfo) -> Sentence:
    player = spec.player(act.player).name
    if act.visual:
        return Sentence(
            f"Is this a win for {player}?",
            "Yes, that is a win.",
            "No, that is not a win.",
            yes_means_win=True,
        )
    first = act.functions[0]
    if isinstance(first, WinProperty):
        return _property_sentence(spec, first.feature)
    if len(act.functions) == 1 and isinstance(first, Permute):
        return Sentence(
            f"Does it matter in which order I put my {spec.piece_word}s on the board?",
            "Yes, the order matters.",
            "No, any order ends in a win.",
            yes_means_win=False,
        )
    if len(act.functions) == 1 and isinstance(first, Translate) and first.offset is None:
        return Sentence(
            "Is it still a win in any row and any column?", "Yes!", "No.", yes_means_win=True
        )
    clauses = " and ".join(_clause(spec, f) for f in act.functions)
    if act.win_value is True:
        return Sentence(f"If {clauses}, I still win, right?", "Yes!", "No.", yes_means_win=True)
    return Sentence(f"If {clauses}, do I still win?", *_STILL_WINS, yes_means_win=True)


def _other_player(spec: GameSpec) -> Sentence:
    return Sentence(
        "If the other player has pieces elsewhere on the board, is it still my win?",
        "Yes, they have no effect on it.",
        "No, they can spoil it.",
        yes_means_win=True,
    )


def sentence(spec: GameSpec, act: RobotAct) -> Sentence | None:
    """The words of a yes/no question; None for the acts that are not one."""
    if isinstance(act, RequestInfo):
        return _request_info(spec, act)
    if isinstance(act, RequestOtherPlayer):
        return _other_player(spec)
    return None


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


def robot_says(spec: GameSpec, act: RobotAct, first_rule: bool = True) -> str:
    if isinstance(act, Start):
        return f"Hello! Would you teach me how to play {spec.title}?"
    if isinstance(act, Finish):
        return "I think I know enough to play now. Thank you, goodbye!"
    if isinstance(act, RequestNewWinCondition):
        return (
            "Could you show me a way to win?"
            if first_rule
            else "Could you show me another way to win?"
        )
    words = sentence(spec, act)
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
