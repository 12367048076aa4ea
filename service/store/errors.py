"""What can go wrong when events meet a database, as types a caller can catch.

Every message is one line that names the thing involved (stream, version, line, file),
so a person reading a terminal knows what to fix without a traceback.
"""

from __future__ import annotations


class StoreError(Exception):
    """Base of every event-store error."""


class LeaseHeldError(StoreError):
    """Another live process writes here: a second writer stops before it writes anything."""


class ConcurrencyError(StoreError):
    """Another writer appended to the stream first: re-read it and decide again."""

    def __init__(self, stream_id: str, expected_version: int, actual_version: int | None) -> None:
        self.stream_id = stream_id
        self.expected_version = expected_version
        self.actual_version = actual_version
        found = "a concurrent append" if actual_version is None else f"version {actual_version}"
        super().__init__(
            f"stream {stream_id!r}: expected version {expected_version}, found {found}; "
            f"version {expected_version + 1} was already written by another writer"
        )


class DatabaseLockedError(StoreError):
    """The database stayed locked by another writer for longer than the busy timeout."""


class EventDecodeError(StoreError):
    """A stored event this code cannot turn back into a domain event."""


class UnknownEventTypeError(EventDecodeError):
    def __init__(self, event_type: str, where: str) -> None:
        self.event_type = event_type
        super().__init__(f"{where}: unknown event type {event_type!r}; this code cannot read it")


class NewerSchemaVersionError(EventDecodeError):
    def __init__(self, event_type: str, version: int, current: int, where: str) -> None:
        self.event_type = event_type
        self.version = version
        self.current = current
        super().__init__(
            f"{where}: {event_type} has schema version {version}, newer than this code's "
            f"{current}; upgrade showme to read it"
        )


class MissingUpcasterError(EventDecodeError):
    def __init__(self, event_type: str, version: int, where: str) -> None:
        super().__init__(f"{where}: no upcaster from {event_type} v{version} to v{version + 1}")


class InvalidEventError(EventDecodeError):
    """The payload, once upcast, does not validate against the event model."""


class ImportFileError(StoreError):
    """A JSON Lines file that cannot be imported; `line` is 1-based."""

    def __init__(self, source: str, line: int, reason: str) -> None:
        self.source = source
        self.line = line
        super().__init__(f"{source}, line {line}: {reason}; nothing was imported")
