"""Seeded draws for the semi-random policy, without global random state.

Every draw is a hash of the learner's seed, its place in the learner's history and a
counter, so the same events always give the same choices: replay is exact, and the pure
core never imports `random` or reads a clock.
"""

from __future__ import annotations

import hashlib
from collections.abc import Sequence
from typing import TypeVar

T = TypeVar("T")


class SeededDraws:
    def __init__(self, *key: object) -> None:
        self._key = ":".join(str(k) for k in key)
        self._count = 0

    def below(self, n: int) -> int:
        """A number in range(n), uniform up to a bias of n / 2**64."""
        digest = hashlib.blake2b(f"{self._key}:{self._count}".encode(), digest_size=8).digest()
        self._count += 1
        return int.from_bytes(digest, "big") % n

    def choice(self, options: Sequence[T]) -> T:
        if not options:
            raise IndexError("cannot choose from nothing")
        return options[self.below(len(options))]
