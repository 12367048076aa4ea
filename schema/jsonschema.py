"""JSON Schema of every payload that crosses a process boundary or lands in the store, so
clients in other languages can validate what they send and read."""

from __future__ import annotations

from typing import Any

from pydantic import TypeAdapter

from showme.schema.acts import Question, RobotAct, TeacherAct
from showme.schema.board import Board
from showme.schema.events import Event
from showme.schema.game import GameSpec
from showme.schema.wire import Message

DOCUMENTS: dict[str, Any] = {
    "board": Board,
    "game-spec": GameSpec,
    "question": Question,
    "robot-act": RobotAct,
    "teacher-act": TeacherAct,
    "event": Event,
    "wire-message": Message,
}


def json_schemas() -> dict[str, dict[str, Any]]:
    return {name: TypeAdapter(model).json_schema() for name, model in DOCUMENTS.items()}
