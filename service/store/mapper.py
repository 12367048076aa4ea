"""The one place that knows both domain events and stored rows.

A stored row keeps the envelope (`type`, `schema_version`, `session_id`) in columns and
the rest of the event in a JSON payload. Reading refuses what this code cannot honestly
understand (an unknown type, a version from the future) instead of guessing, and lifts
older versions through the upcasters in `upcasters.py`.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Mapping
from functools import cache, lru_cache
from typing import Any, get_args

from pydantic import BaseModel, ValidationError

from showme.schema.events import Event
from showme.service.store.errors import (
    InvalidEventError,
    MissingUpcasterError,
    NewerSchemaVersionError,
    UnknownEventTypeError,
)
from showme.service.store.upcasters import UPCASTERS, Upcaster

_ENVELOPE = frozenset({"type", "schema_version", "session_id"})
_EXCLUDED = set(_ENVELOPE)


@cache
def event_classes() -> Mapping[str, type[BaseModel]]:
    """Every member of the `Event` union by its `type` tag."""
    union = get_args(Event)[0]
    classes: dict[str, type[BaseModel]] = {}
    for cls in get_args(union):
        classes[cls.model_fields["type"].default] = cls
    return classes


@cache
def current_versions() -> Mapping[str, int]:
    """The schema version this code writes for each event type."""
    return {t: int(c.model_fields["schema_version"].default) for t, c in event_classes().items()}


def encode(event: Event) -> tuple[str, int, str, dict[str, Any]]:
    """`(type, schema_version, session_id, payload)` of a domain event, as written."""
    payload = event.model_dump(mode="json", exclude=_EXCLUDED)
    return event.type, current_versions()[event.type], event.session_id, payload


def encode_json(event: Event) -> tuple[str, int, str, str]:
    """`encode` with the payload as JSON text, serialized by pydantic in one pass: the
    append hot path. The same JSON value as `encode`'s payload, written compactly."""
    payload = event.__pydantic_serializer__.to_json(event, exclude=_EXCLUDED).decode()
    return event.type, current_versions()[event.type], event.session_id, payload


def upcast(
    event_type: str,
    version: int,
    payload: dict[str, Any],
    *,
    where: str,
    upcasters: Mapping[tuple[str, int], Upcaster] = UPCASTERS,
) -> dict[str, Any]:
    """Lift `payload` from `version` to the current version of its type, step by step."""
    current = current_versions().get(event_type)
    if current is None:
        raise UnknownEventTypeError(event_type, where)
    if version > current:
        raise NewerSchemaVersionError(event_type, version, current, where)
    while version < current:
        step = upcasters.get((event_type, version))
        if step is None:
            raise MissingUpcasterError(event_type, version, where)
        payload = step(payload)
        version += 1
    return payload


def decode(
    event_type: str,
    version: int,
    session_id: str,
    payload: dict[str, Any],
    *,
    where: str,
    upcasters: Mapping[tuple[str, int], Upcaster] = UPCASTERS,
) -> Event:
    """The domain event of a stored row; `where` names the row in error messages."""
    lifted = upcast(event_type, version, payload, where=where, upcasters=upcasters)
    cls = event_classes()[event_type]
    fields = {**lifted, "type": event_type, "session_id": session_id}
    fields["schema_version"] = current_versions()[event_type]
    try:
        event: Event = cls.model_validate(fields)  # type: ignore[assignment]
    except ValidationError as exc:
        raise invalid_event(exc, where, event_type, version) from exc
    return event


def invalid_event(
    exc: ValidationError, where: str, event_type: str, version: int
) -> InvalidEventError:
    """The one-line refusal of a row pydantic would not validate: its first error, placed."""
    first = exc.errors()[0]
    at = ".".join(str(p) for p in first["loc"])
    return InvalidEventError(f"{where}: {event_type} v{version} invalid at {at}: {first['msg']}")


@cache
def _type_envelope(event_type: str) -> str:
    """The JSON text of an event's envelope up to its session id, per type."""
    return f'"type":{json.dumps(event_type)},"schema_version":{current_versions()[event_type]},'


@lru_cache(maxsize=1024)
def _session_envelope(session_id: str) -> str:
    return f'"session_id":{json.dumps(session_id)}}}'


def decode_json(
    event_type: str,
    version: int,
    session_id: str,
    payload_json: str,
    *,
    where: Callable[[], str],
    upcasters: Mapping[tuple[str, int], Upcaster] = UPCASTERS,
) -> Event:
    """`decode` of a payload still in JSON text: the hot path of every replay; `where()`
    names the row, and is only asked when the row cannot be decoded.

    An event at the current version goes straight to pydantic's JSON parser, its envelope
    spliced in last (so it wins over any stray key of the payload); that halves the cost
    of a read. Older versions need the dict for their upcasters and take `decode`.
    """
    current = current_versions().get(event_type)
    body = payload_json if payload_json.endswith("}") else payload_json.strip()
    if current is None or version != current or not body.endswith("}"):
        return decode(
            event_type,
            version,
            session_id,
            json.loads(payload_json),
            where=where(),
            upcasters=upcasters,
        )
    head = body[:-1].rstrip()
    envelope = _type_envelope(event_type) + _session_envelope(session_id)
    text = head + ("" if head.endswith("{") else ",") + envelope
    try:
        event: Event = event_classes()[event_type].model_validate_json(text)  # type: ignore[assignment]
    except ValidationError as exc:
        raise invalid_event(exc, where(), event_type, version) from exc
    return event
