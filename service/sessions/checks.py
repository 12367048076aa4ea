"""Everything a command must be before the engine writes anything for it.

A refusal is one `ErrorReply` with a specific code and a reason a person reads at a
glance; nothing is committed for a command that fails here. The limits are documented in
the tables of docs/wire.md.
"""

from __future__ import annotations

import json
import re
from collections.abc import Sequence
from typing import Any

from pydantic import BaseModel, ValidationError

from showme.schema.game import UnknownGameError, game_spec
from showme.schema.game_file import GameFileError
from showme.schema.keys import name_problem
from showme.schema.wire import ErrorReply, PlayMove, SessionParams, StartSession
from showme.service.dialog.policies import UnknownPolicyError, policy_named
from showme.service.play.position import Move, MoveRules, Position
from showme.service.sessions.games import AnyGame, GameNames
from showme.service.sessions.policy_file import shipped_policies

ANY_GAME = AnyGame()

MAX_PAYLOAD_BYTES = 256 * 1024
"""The largest message dialogd reads (a demonstration of a 15 x 15 board is ~10 KiB)."""
MAX_PARAMS_BYTES = 4 * 1024


def one_line(error: ValidationError) -> str:
    """Pydantic's reasons, each as `field: message`, joined on one line."""
    parts = []
    for item in error.errors():
        where = ".".join(str(p) for p in item["loc"]) or "value"
        parts.append(f"{where}: {item['msg']}")
    return "; ".join(parts)


def name_refusal(kind: str, name: str) -> ErrorReply | None:
    problem = name_problem(name)
    return ErrorReply(code="bad_name", message=f"{kind} {problem}") if problem else None


IDS = ("learner", "session_id", "correlation_id")
"""The fields of a command that name something: every one must follow the name rule,
whatever the command (they become key chunks, and they are echoed in replies)."""
CONTROL = re.compile("[\x00-\x1f\x7f-\x9f\u202a-\u202e\u2066-\u2069]")
"""Characters that move a terminal's cursor, clear it, or turn text around (C0, DEL, C1
and the bidirectional overrides): refused in every text a command carries, since a text
is stored and later printed to somebody's terminal."""


def command_refusal(m: BaseModel) -> ErrorReply | None:
    """Why a command cannot be taken whatever it is (None: it can): an id that breaks the
    name rule, or a control character in any of its texts."""
    for field in IDS:
        value = getattr(m, field, None)
        if isinstance(value, str) and (refusal := name_refusal(field, value)):
            return refusal
    where = _control_in(m.model_dump(), "")
    if where is not None:
        return ErrorReply(code="bad_text", message=f"{where}: control characters are not taken")
    return None


def _control_in(value: Any, where: str) -> str | None:
    """The first place in `value` (as `field.field[index]`) holding a control character."""
    if isinstance(value, str):
        found = CONTROL.search(value)
        if found is None:
            return None
        return f"{where or 'text'} (U+{ord(found.group()):04X} at {found.start()})"
    if isinstance(value, dict):
        items: Any = value.items()
    elif isinstance(value, list | tuple):
        items = ((f"[{i}]", v) for i, v in enumerate(value))
    else:
        return None
    for key, inner in items:
        joined = f"{where}{key}" if str(key).startswith("[") else f"{where}.{key}".lstrip(".")
        found_at = _control_in(inner, joined)
        if found_at is not None:
            return found_at
    return None


def start_refusal(m: StartSession, games: GameNames = ANY_GAME) -> ErrorReply | None:
    """Why this StartSession cannot start anything (None: it can). `games`: which games
    it may name (dialogd: registered names only, `games`)."""
    refusal = name_refusal("learner", m.learner)
    if refusal is None and m.session_id is not None:
        refusal = name_refusal("session", m.session_id)
    if refusal is not None:
        return refusal
    try:
        game_spec(games.resolve(m.game))
        policy_named(m.policy, shipped_policies())
    except (UnknownGameError, GameFileError) as error:
        return ErrorReply(code="unknown_game", message=str(error))
    except UnknownPolicyError as error:
        return ErrorReply(code="unknown_policy", message=str(error))
    size = len(json.dumps(m.params, default=str))
    if size > MAX_PARAMS_BYTES:
        return ErrorReply(
            code="too_large", message=f"params are {size} bytes; at most {MAX_PARAMS_BYTES}"
        )
    try:
        SessionParams.model_validate(m.params)
    except ValidationError as error:
        return ErrorReply(code="bad_params", message=f"params: {one_line(error)}")
    if len(m.teacher) > 64:
        return ErrorReply(code="bad_name", message="teacher kinds are at most 64 characters")
    return None


def game_refusal(learner: str) -> ErrorReply | None:
    """Why a game command naming `learner` cannot be served (None: it can). The moves
    themselves are checked against the game's move rules where the game is known."""
    return name_refusal("learner", learner)


def legal_move(rules: MoveRules, legal: list[Move], m: PlayMove) -> Move | ErrorReply:
    """The legal move `m` names: the piece may be left out where only one fits."""

    def index(code: str | None) -> int | None:
        if code is None:
            return None
        return rules.pieces.index(code) if code in rules.pieces else -2

    piece, give = index(m.piece), index(m.give)
    found = [
        mv for mv in legal if mv[0] == m.cell and piece in (None, mv[1]) and give in (None, mv[2])
    ]
    if len(found) == 1:
        return found[0]
    if len(found) > 1:
        return ErrorReply(code="illegal_move", message=f"say which piece goes on cell {m.cell}")
    cells = sorted({mv[0] for mv in legal})
    return ErrorReply(
        code="illegal_move",
        message="that move is not legal now: the cells open are " + " ".join(map(str, cells)),
    )


def line_problem(rules: MoveRules, pos: Position, player: int, cells: Sequence[int]) -> str | None:
    """Why `cells` cannot be the line the teacher says they won with (None: they can)."""
    if not cells:
        return "the robot sees no line there: say which cells make yours (PlayMove.cells)"
    mine = set(rules.own_pieces[player]) if not rules.shared else set(range(len(rules.pieces)))
    for cell in cells:
        if not 0 <= cell < rules.cells or not pos.stacks[cell] or pos.stacks[cell][-1] not in mine:
            return f"cell {cell} does not hold a piece of yours"
    return None
