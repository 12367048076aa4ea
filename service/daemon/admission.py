"""What dialogd takes into its queue: bounded in count, in bytes and per identity.

A query is weighed on Zenoh's thread before it is queued; beyond a bound it is answered
`busy` at once and dropped, so a flood costs a refusal each, not memory (docs/wire.md).
"""

from __future__ import annotations

import threading
from collections import Counter

MOST_QUEUED = 1024
"""Commands waiting at once, all identities together."""
MOST_QUEUED_BYTES = 32 * 1024 * 1024
"""Their payloads' bytes together."""
MOST_QUEUED_PER_IDENTITY = 256
"""Commands one identity may have waiting (every teacher of one host is one identity)."""


class Admission:
    """Counts what is queued; `admit` before queueing, `done` once it is answered."""

    def __init__(
        self,
        most: int = MOST_QUEUED,
        most_bytes: int = MOST_QUEUED_BYTES,
        most_per_identity: int = MOST_QUEUED_PER_IDENTITY,
    ) -> None:
        self.most, self.most_bytes, self.most_per_identity = most, most_bytes, most_per_identity
        self._lock = threading.Lock()
        self._count = 0
        self._bytes = 0
        self._by_identity: Counter[str] = Counter()

    def admit(self, identity: str, size: int) -> str | None:
        """None when the command is counted in; else why it is refused."""
        with self._lock:
            if self._by_identity[identity] >= self.most_per_identity:
                return f"{identity} has {self.most_per_identity} commands waiting: wait for replies"
            if self._count >= self.most or self._bytes + size > self.most_bytes:
                return "dialogd has as much work waiting as it takes: try again in a moment"
            self._count += 1
            self._bytes += size
            self._by_identity[identity] += 1
            return None

    def done(self, identity: str, size: int) -> None:
        with self._lock:
            self._count -= 1
            self._bytes -= size
            self._by_identity[identity] -= 1
            if self._by_identity[identity] <= 0:
                del self._by_identity[identity]

    @property
    def queued(self) -> int:
        with self._lock:
            return self._count
