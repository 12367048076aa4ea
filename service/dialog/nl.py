"""Natural-language templates for every act, robot side and teacher side.

Sentences are built from the act's structure (its functions, player and win value), so a
new combination of functions gets a sentence without a new template. The wording is ours;
the paper's example only shows the kind of sentence meant.
"""

from __future__ import annotations

from showme.schema.acts import (
    Affirm,
    Finish,
    Inform,
    Negate,
    RequestInfo,
    RequestNewWinCondition,
    RequestOtherPlayer,
    RobotAct,
    Start,
    TeacherAct,
    TeacherFinish,
    TeacherStart,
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


def _property_question(spec: GameSpec, feature: str) -> str:
    pieces = spec.piece_word + "s"
    if feature == "quantity":
        return f"Is it a win because of the number of {pieces} on the board?"
    if feature == "pattern":
        return f"Is it a win because of the shape my {pieces} make?"
    if feature == "as_before":
        return (
            f"Do the {pieces}' features count here as they did in my first way to win: "
            "what they share matters, the rest does not?"
        )
    if feature == "shared":
        return (
            f"If my {pieces} shared another feature instead, the same for all of them, "
            "would it still be a win?"
        )
    if feature == "longer":
        return f"If I make the line longer with one more of my {pieces}, is it still a win?"
    return f"Does the {feature} of the {pieces} matter for this win?"


def _request_info(spec: GameSpec, act: RequestInfo) -> str:
    player = spec.player(act.player).name
    if act.visual:
        return f"Is this a win for {player}?"
    first = act.functions[0]
    if isinstance(first, WinProperty):
        return _property_question(spec, first.feature)
    if len(act.functions) == 1 and isinstance(first, Permute):
        return f"Does it matter in which order I put my {spec.piece_word}s on the board?"
    if len(act.functions) == 1 and isinstance(first, Translate) and first.offset is None:
        return "Is it still a win in any row and any column?"
    clauses = " and ".join(_clause(spec, f) for f in act.functions)
    if act.win_value is True:
        return f"If {clauses}, I still win, right?"
    return f"If {clauses}, do I still win?"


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
    if isinstance(act, RequestOtherPlayer):
        return "If the other player has pieces elsewhere on the board, is it still my win?"
    return _request_info(spec, act)


def _yes_no(question: RobotAct, value: bool) -> str:
    if isinstance(question, RequestOtherPlayer):
        return "Yes, they have no effect on it." if value else "No, they can spoil it."
    if isinstance(question, RequestInfo):
        functions = question.functions
        if len(functions) == 1 and isinstance(functions[0], Permute) and not question.visual:
            return "No, any order ends in a win." if value else "Yes, the order matters."
        if question.visual:
            return "Yes, that is a win." if value else "No, that is not a win."
    return "Yes!" if value else "No."


def teacher_says(spec: GameSpec, question: RobotAct, act: TeacherAct) -> str:
    if isinstance(act, TeacherStart):
        return "Hi! Yes, gladly."
    if isinstance(act, TeacherFinish):
        return "Bye!"
    if isinstance(act, Inform) and act.demonstration is not None:
        cells = ", ".join(str(c) for c in act.demonstration.pattern)
        return f"Here is one: I put {spec.piece_word}s on cells {cells}. I am done."
    if isinstance(act, Negate) and isinstance(question, RequestNewWinCondition):
        return "You already know every way to win."
    if isinstance(act, Affirm | Negate | Inform) and not isinstance(question, Start | Finish):
        value = isinstance(act, Affirm) or (isinstance(act, Inform) and bool(act.value))
        return _yes_no(question, value)
    return "..."
