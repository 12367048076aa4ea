"""Upcasters: turn an older stored payload into the next version's, one step at a time.

Stored events are never rewritten; an old payload is lifted on every read instead. The
registry is plain data keyed by `(type, from_version)`; reading a v0 event when the code
is at v2 applies (type, 0) then (type, 1). Each upcaster takes and returns a payload
dict without the envelope fields (`type`, `schema_version`, `session_id`).

History kept here:

- `TurnExchanged` v0 (the first draft of the exchange, kept in `tests/data` to prove the
  path) called the robot side `question` and the teacher side `answer`, and timed only
  the answer in `answer_seconds`. v1 names the sides `agent` and `teacher` and keeps any
  number of timings in `timings`.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

Payload = dict[str, Any]
Upcaster = Callable[[Payload], Payload]


def turn_exchanged_v0_to_v1(payload: Payload) -> Payload:
    """v0 `question`/`answer`/`answer_seconds` become v1 `agent`/`teacher`/`timings`."""
    lifted = {k: v for k, v in payload.items() if k not in ("question", "answer", "answer_seconds")}
    lifted["agent"] = payload["question"]
    lifted["teacher"] = payload["answer"]
    seconds = payload.get("answer_seconds")
    lifted["timings"] = {} if seconds is None else {"answer_s": float(seconds)}
    return lifted


UPCASTERS: Mapping[tuple[str, int], Upcaster] = {
    ("TurnExchanged", 0): turn_exchanged_v0_to_v1,
}
