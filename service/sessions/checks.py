"""Everything a command must be before the engine writes anything for it.

A refusal is one `ErrorReply` with a specific code and a reason a person reads at a
glance; nothing is committed for a command that fails here. The limits are documented in
the README's wire table.
"""

from __future__ import annotations

import json

from pydantic import ValidationError

from showme.schema.game import UnknownGameError, game_spec
from showme.schema.game_file import GameFileError
from showme.schema.keys import name_problem
from showme.schema.wire import ErrorReply, SessionParams, StartSession
from showme.service.dialog.policies import UnknownPolicyError, policy_named
from showme.service.sessions.games import AnyGame, GameNames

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
        policy_named(m.policy)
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
