"""Natural-language templates for every act, robot side and teacher side.

Sentences are built from the act's structure (its functions, player and win value), so a
new combination of functions gets a sentence without a new template. The wording is ours;
the paper's example only shows the kind of sentence meant.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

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

_NUMBERS = ("no", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine")


def _mine(spec: GameSpec, count: int | None) -> str:
    """What moves, named: "my four discs" (shared pieces: "these four pieces")."""
    number = "" if count is None else f"{_NUMBERS[count] if count < 10 else count} "
    owner = "my" if spec.owner_feature is not None else "these"
    return f"{owner} {number}{spec.piece_word}{'' if count == 1 else 's'}"


def _steps(count: int, unit: str, forward: str, back: str) -> str:
    many = "" if abs(count) == 1 else "s"
    return f"{abs(count)} {unit}{many} {forward if count > 0 else back}"


def _clause(spec: GameSpec, f: Function, count: int | None) -> str:
    pieces, mine = spec.piece_word + "s", _mine(spec, count)
    if isinstance(f, Permute):
        if spec.owner_feature is None:
            return f"{mine} are placed in any order"
        return f"I place {mine} in any order"
    if isinstance(f, Translate):
        if f.offset is None:
            return f"I move {mine} to any row and column where they fit"
        rows, cols = f.offset
        moves = [_steps(rows, "row", "up", "down")] if rows else []
        moves += [_steps(cols, "column", "to the right", "to the left")] if cols else []
        return f"I move {mine} {' and '.join(moves)}"
    if isinstance(f, Rotate):
        if f.angle is None:
            return f"I turn {mine} to every angle that fits on the board"
        way = "anticlockwise" if f.angle > 0 else "clockwise"
        return f"I turn {mine} {abs(f.angle)} degrees {way}"
    if isinstance(f, AddPiece):
        where = "anywhere" if f.position is None else f"on cell {f.position}"
        if spec.owner_feature is None:  # shared pieces: nobody's own
            return f"another piece is added {where}"
        return f"one of the other player's {pieces} is added {where}"
    if isinstance(f, RemovePiece):
        return f"I take one of {mine} away"
    if isinstance(f, ReplacePieces):
        return f"{mine} all had another {f.feature}, the same for all of them"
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


def _property_sentence(spec: GameSpec, feature: str, count: int | None) -> Sentence:
    pieces, mine = spec.piece_word + "s", _mine(spec, count)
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
            f"Does the shape {mine} make matter for this win?",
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
            f"If {mine} shared another feature instead, the same for all of them, "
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


def _request_info(spec: GameSpec, act: RequestInfo, count: int | None) -> Sentence:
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
        return _property_sentence(spec, first.feature, count)
    if len(act.functions) == 1 and isinstance(first, Permute):
        return Sentence(
            f"Does it matter in which order I put {_mine(spec, count)} on the board?",
            "Yes, the order matters.",
            "No, any order ends in a win.",
            yes_means_win=False,
        )
    if len(act.functions) == 1 and isinstance(first, Translate) and first.offset is None:
        return Sentence(
            f"Do {_mine(spec, count)} still win in any row and any column where they fit?",
            "Yes, anywhere they fit.",
            "No, not everywhere.",
            yes_means_win=True,
        )
    # What moves is named once, then "them": "If I move my four discs ... and turn them".
    mine, said = _mine(spec, count), list[str]()
    for clause in (_clause(spec, f, count) for f in act.functions):
        if any(mine in before for before in said):
            clause = clause.replace(mine, "them").replace("I turn", "turn")
        said.append(clause)
    clauses = " and ".join(said)
    if act.win_value is True:
        return Sentence(f"If {clauses}, I still win, right?", "Yes!", "No.", yes_means_win=True)
    return Sentence(f"If {clauses}, do I still win?", *_STILL_WINS, yes_means_win=True)


def _other_player(spec: GameSpec, count: int | None) -> Sentence:
    return Sentence(
        f"If the other player has {spec.piece_word}s elsewhere on the board, "
        f"do {_mine(spec, count)} still win?",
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
