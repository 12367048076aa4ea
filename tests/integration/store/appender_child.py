"""Child process of the SIGKILL test: append exchanges forever, acknowledging each commit.

A version is printed (and flushed) only after `append` returned, i.e. after the
transaction committed; whatever the parent reads from the pipe was acknowledged.
"""

from __future__ import annotations

import random
import sys

from synthetic import exchange, fold_beliefs, initial_beliefs
from synthetic import session_started as started

from showme.service.store import SnapshotPolicy, StateSource, open_store

STREAM = "learner/killed/connect4"


def main(url: str) -> None:
    store = open_store(url, policy=SnapshotPolicy(every=20))
    state, version = initial_beliefs(), 0
    for item in store.read(STREAM):
        state, version = fold_beliefs(state, item.event), item.stream_version
    session = f"s{version}"
    store.append(STREAM, version, [started(session, learner="killed")])
    version += 1
    print(version, flush=True)
    rng, turn = random.Random(version), 1
    while True:
        batch = exchange(session, turn, rng)
        for event in batch:
            state = fold_beliefs(state, event)
        source = StateSource(1, lambda s=state: s)  # type: ignore[misc]
        store.append(STREAM, version, batch, state=source)
        version, turn = version + len(batch), turn + 1
        print(version, flush=True)


if __name__ == "__main__":
    main(sys.argv[1])
