"""dialogd's resume time: a start for a learner with a long stream, through the daemon.

The real dialogd code path on the bench's long logs: `bootstrap` wires the session engine
to a Zenoh session on loopback and to the SQLite store (taking the store's lease and its
unfinished sessions, as a daemon does), then each `StartSession` for an existing learner
is timed from its arrival at the engine to the resumed learner's next question published
on the bus. The store loads the learner from its latest snapshot and the events after it:
each start after the first finds the learner no longer live in the daemon (as after a
restart), so every repeat reads the store.
"""

from __future__ import annotations

import statistics
import time
from typing import Any

from showme.bus import Bus, zenoh_config
from showme.schema.wire import SessionInfo, StartSession
from showme.service.daemon.dialogd import bootstrap
from showme.service.store import open_store
from showme.stack import endpoint, free_port

REPEATS = 5


def dialogd_resume_ms(url: str, streams: dict[int, str], start: StartSession) -> dict[str, Any]:
    """Median ms per log length; `start` is the command, its learner replaced per log."""
    store = open_store(url)
    bus = Bus.open(zenoh_config(listen=[endpoint(free_port())]))
    figures: dict[str, float] = {}
    try:
        daemon = bootstrap(bus, store, no_robot=True)
        for length, stream in streams.items():
            times = []
            for _ in range(REPEATS):
                command = start.model_copy(update={"learner": stream})
                began = time.perf_counter()
                reply = daemon.engine.handle(command)
                times.append((time.perf_counter() - began) * 1e3)
                if not isinstance(reply, SessionInfo) or reply.status != "running":
                    raise RuntimeError(f"dialogd did not resume {stream}: {reply}")
                daemon.engine.forget(reply.session_id)  # the next start reads the store again
            figures[str(length)] = round(statistics.median(times), 2)
        daemon.lease.release()
    finally:
        bus.close()
        store.close()
    return {"dialogd_resume_ms": figures}
