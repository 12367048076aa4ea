"""`showme bench store`: append throughput, resume time and replay speed of the store.

`showme bench store` runs it with the real learner (`clients/bench/store.py`); the learner
is a parameter (`LearnerFold`), so the suite runs it quickly with the stand-ins of
`tools/synthetic.py`. The long logs, resume and replay are `store_logs.py`'s.

Append is measured side by side with plain `sqlite3` writing the same rows from the same
events (`raw_sqlite3_...`), and with plain `sqlite3` given those rows already encoded
(`raw_sqlite3_preencoded_...`, SQLite's floor); see `plain_writer.py`. They take turns,
25 exchanges each, so that all see the same machine, and each reports the rate of its
fastest turn, as `timeit` takes the best of its repeats: on a shared machine other
processes and their fsyncs only ever add time, and more often to the longer turns, which
a median then counts against whoever does more per exchange. The learner's fold runs
before any clock starts; the store's figure includes everything `append` does (version
check, encoding, positions read back, snapshot dumps).
"""

from __future__ import annotations

import random
import statistics
import tempfile
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import partial
from itertools import accumulate
from pathlib import Path
from typing import Any

from showme.clients.bench.plain_writer import PlainWriter
from showme.clients.bench.store_logs import (
    ExchangeMaker,
    LearnerFold,
    StartMaker,
    resume_and_replay,
)
from showme.schema.events import Event
from showme.service.store import StateSource, Synchronous, open_store


def run_store_bench(
    *,
    learner: LearnerFold[Any],
    make_exchange: ExchangeMaker,
    make_start: StartMaker,
    lengths: Sequence[int] = (1000, 10000),
    append_exchanges: int = 2000,
    snapshot_every: int = 250,
    workdir: Path | None = None,
    on_logs: Callable[[str, dict[int, str]], dict[str, Any]] | None = None,
    step: Callable[[str], None] = lambda _: None,
) -> dict[str, Any]:
    """Measure the store on SQLite files in `workdir` (a temporary folder by default).
    `on_logs(url, streams by length)` measures more on the long logs once they are built;
    `step(what)` is told each of the `steps_of(...)` steps as it begins."""
    with tempfile.TemporaryDirectory(prefix="showme-bench-") as scratch:
        folder = workdir or Path(scratch)
        step("the exchanges to append")
        per_exchange = _events_per_exchange(make_exchange)
        result: dict[str, Any] = {"backend": "sqlite", "fold": learner.name}
        result["events_per_exchange"] = per_exchange
        work = _append_work(learner, make_start, make_exchange, append_exchanges)
        for sync in ("FULL", "NORMAL"):
            step(f"appending, synchronous={sync}")
            rates, key = _append_side_by_side(folder, sync, learner, work), sync.lower()
            result[f"exchanges_per_s_{key}"] = round(rates["store"], 1)
            result[f"events_per_s_{key}"] = round(rates["store"] * per_exchange, 1)
            result[f"raw_sqlite3_exchanges_per_s_{key}"] = round(rates["plain"], 1)
            result[f"store_over_raw_{key}"] = round(rates["store"] / rates["plain"], 3)
            result[f"raw_sqlite3_preencoded_exchanges_per_s_{key}"] = round(rates["floor"], 1)
        del work  # its states are the bench's largest object: gone before the long logs
        result.update(
            resume_and_replay(
                folder, learner, make_start, make_exchange, tuple(lengths), snapshot_every, step
            )
        )
        if on_logs is not None:
            step("dialogd resuming the logs")
            streams = {length: f"bench-{length}" for length in lengths}
            result.update(on_logs(f"sqlite:///{folder / 'resume.db'}", streams))
    return result


def steps_of(lengths: Sequence[int], on_logs: bool) -> int:
    """How many steps `run_store_bench` tells of, for a progress bar."""
    return 3 + len(lengths) + 1 + int(on_logs)


def _events_per_exchange(make: ExchangeMaker, sample: int = 200) -> float:
    rng = random.Random(0)
    return round(statistics.mean(len(make("s", turn, rng)) for turn in range(1, sample + 1)), 2)


@dataclass(frozen=True)
class AppendWork:
    """What both append figures write: one session's start and exchanges, with the
    learner's state after each exchange (folded before any clock starts)."""

    start: Event
    batches: list[list[Event]]
    states: list[Any]


def _append_work(
    learner: LearnerFold[Any], start: StartMaker, make: ExchangeMaker, count: int
) -> AppendWork:
    rng, first = random.Random(1), start("s")
    state = learner.evolve(learner.initial, first)
    batches, states = [], []
    for turn in range(1, count + 1):
        batch = make("s", turn, rng)
        for event in batch:
            state = learner.evolve(state, event)
        batches.append(batch)
        states.append(state)
    return AppendWork(first, batches, states)


def _append_side_by_side(
    folder: Path, sync: Synchronous, learner: LearnerFold[Any], work: AppendWork, chunk: int = 25
) -> dict[str, float]:
    """Exchanges per second through the store (one transaction each, snapshots on), of
    plain `sqlite3` writing the same rows from the same events, and of plain `sqlite3`
    given the rows encoded: `chunk` exchanges of each in turn."""
    stream = "bench-append"
    store = open_store(f"sqlite:///{folder / f'append-{sync}.db'}", synchronous=sync)
    store.append(stream, 0, [work.start])
    plain = PlainWriter(folder / f"plain-{sync}.db", sync, stream, work.start)
    versions = list(accumulate((len(b) for b in work.batches[:-1]), initial=1))
    dumps = [StateSource(learner.state_version, partial(learner.dump, s)) for s in work.states]
    together = zip(versions, work.batches, dumps, strict=True)
    prepared = [plain.prepare(v, b, d) for v, b, d in together]
    floor = PlainWriter(folder / f"floor-{sync}.db", sync, stream, work.start)
    contenders: dict[str, Callable[[int], object]] = {
        "store": lambda i: store.append(stream, versions[i], work.batches[i], state=dumps[i]),
        "plain": lambda i: plain.write(prepared[i]),
        "floor": lambda i: floor.write(prepared[i], encoded=True),
    }
    rates: dict[str, list[float]] = {name: [] for name in contenders}
    for at in range(0, len(work.batches), chunk):
        part = range(at, min(at + chunk, len(work.batches)))
        for name, write in contenders.items():
            started = time.perf_counter()
            for i in part:
                write(i)
            rates[name].append(len(part) / (time.perf_counter() - started))
    store.close()
    plain.close()
    floor.close()
    return {name: max(found) for name, found in rates.items()}


def print_table(result: dict[str, Any]) -> None:
    print(f"event store bench ({result['backend']}, fold: {result['fold']})")
    print(f"  events per exchange      {result['events_per_exchange']}")
    for sync in ("full", "normal"):
        print(
            f"  append, synchronous={sync.upper():<6} {result[f'exchanges_per_s_{sync}']:>9} "
            f"exchanges/s  {result[f'events_per_s_{sync}']:>9} events/s"
        )
        print(
            f"    plain sqlite3, same rows {result[f'raw_sqlite3_exchanges_per_s_{sync}']:>9} "
            f"exchanges/s  store/raw {result[f'store_over_raw_{sync}']}; rows pre-encoded "
            f"{result[f'raw_sqlite3_preencoded_exchanges_per_s_{sync}']}"
        )
    for length, ms in result["resume_ms"].items():
        print(
            f"  resume {length:>7} events    {ms:>8} ms with snapshot "
            f"(tail {result['resume_tail_events']}), "
            f"{result['resume_ms_no_snapshot'][length]:>9} ms without"
        )
        print(
            f"    plain sqlite3, same rows {result['raw_sqlite3_resume_ms'][length]:>9} ms"
            f"  the store takes {result['resume_times_raw'][length]}x raw's time"
        )
    print(f"  replay (fold)            {result['replay_events_per_s']:>9} events/s")
    print(
        f"  read + decode            {result['read_decode_events_per_s']:>9} events/s"
        f"  plain sqlite3 {result['raw_sqlite3_read_events_per_s']} events/s,"
        f" store/raw {result['read_store_over_raw']}"
    )
    for length, ms in result.get("dialogd_resume_ms", {}).items():
        print(f"  dialogd resume {length:>7} events: start to next question {ms:>8} ms")
