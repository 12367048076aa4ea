"""`showme bench store`: append throughput, resume time and replay speed of the store.

Run as `python -m showme.service.store.bench [--json]`. The learner is a parameter
(`LearnerFold`): until the learning core is plugged in, exchanges and the fold are the
stand-ins of `synthetic.py`. Resume is measured at its worst: the last snapshot sits
as far behind the head as the snapshot policy allows, so its events must be read,
decoded and folded too.
"""

from __future__ import annotations

import argparse
import json
import random
import statistics
import tempfile
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from typing import Any, Generic, TypeVar

from showme.schema.events import Event
from showme.service.store import SnapshotPolicy, Synchronous, open_store, resume
from showme.service.store.port import JsonObject
from showme.service.store.synthetic import exchange, fold_beliefs, initial_beliefs, session_started

S = TypeVar("S")
ExchangeMaker = Callable[[str, int, random.Random], list[Event]]
StartMaker = Callable[[str], Event]


@dataclass(frozen=True)
class LearnerFold(Generic[S]):
    """What the bench needs of a learner: its fold and how its state goes to JSON."""

    name: str
    initial: S
    evolve: Callable[[S, Event], S]
    dump: Callable[[S], JsonObject]
    load: Callable[[JsonObject], S]
    state_version: int = 1


SYNTHETIC: LearnerFold[Any] = LearnerFold("synthetic", initial_beliefs(), fold_beliefs, dict, dict)


def run_store_bench(
    *,
    learner: LearnerFold[Any] = SYNTHETIC,
    make_exchange: ExchangeMaker = exchange,
    make_start: StartMaker = session_started,
    lengths: Sequence[int] = (1000, 10000, 100000),
    append_exchanges: int = 400,
    snapshot_every: int = 250,
    workdir: Path | None = None,
) -> dict[str, Any]:
    """Measure the store on SQLite files in `workdir` (a temporary folder by default)."""
    with tempfile.TemporaryDirectory(prefix="showme-bench-") as scratch:
        folder = workdir or Path(scratch)
        per_exchange = _events_per_exchange(make_exchange)
        result: dict[str, Any] = {"backend": "sqlite", "fold": learner.name}
        result["events_per_exchange"] = per_exchange
        for sync in ("FULL", "NORMAL"):
            rate = _append_rate(folder, sync, learner, make_start, make_exchange, append_exchanges)
            result[f"exchanges_per_s_{sync.lower()}"] = round(rate, 1)
            result[f"events_per_s_{sync.lower()}"] = round(rate * per_exchange, 1)
        result.update(
            _resume_and_replay(folder, learner, make_start, make_exchange, lengths, snapshot_every)
        )
    return result


def _events_per_exchange(make: ExchangeMaker, sample: int = 200) -> float:
    rng = random.Random(0)
    return round(statistics.mean(len(make("s", turn, rng)) for turn in range(1, sample + 1)), 2)


def _append_rate(
    folder: Path,
    sync: Synchronous,
    learner: LearnerFold[Any],
    start: StartMaker,
    make: ExchangeMaker,
    count: int,
) -> float:
    """Exchanges per second, one transaction each, snapshots on as in production."""
    store = open_store(f"sqlite:///{folder / f'append-{sync}.db'}", synchronous=sync)
    stream, rng, state = "bench/append", random.Random(1), learner.initial
    first = start("s")
    store.append(stream, 0, [first])
    state = learner.evolve(state, first)
    version = 1
    batches = [make("s", turn, rng) for turn in range(1, count + 1)]
    started = time.perf_counter()
    for batch in batches:
        for event in batch:
            state = learner.evolve(state, event)
        store.append(stream, version, batch, state=partial(learner.dump, state))
        version += len(batch)
    elapsed = time.perf_counter() - started
    store.close()
    return count / elapsed


def _build_log(
    url: str,
    stream: str,
    length: int,
    tail: int,
    learner: LearnerFold[Any],
    start: StartMaker,
    make: ExchangeMaker,
) -> int:
    """A stream of at least `length` events, with a snapshot `tail` events behind its head."""
    store = open_store(url, synchronous="NORMAL", policy=SnapshotPolicy(every=0))
    rng, state, turn = random.Random(length), learner.initial, 0
    log: list[Event] = [start(stream)]
    while len(log) < length:
        turn += 1
        log += make(stream, turn, rng)
    snap_at = max(1, len(log) - tail)
    for event in log[:snap_at]:
        state = learner.evolve(state, event)
    for offset in range(0, len(log), 2000):
        store.append(stream, offset, log[offset : offset + 2000])
    store.save_snapshot(stream, snap_at, learner.dump(state))
    store.close()
    return len(log)


def _resume_ms(url: str, stream: str, learner: LearnerFold[Any], snapshot: bool) -> float:
    store = open_store(url, policy=SnapshotPolicy(state_version=learner.state_version))
    times = []
    for _ in range(5 if snapshot else 1):
        started = time.perf_counter()
        resume(
            store,
            stream,
            initial=learner.initial,
            evolve=learner.evolve,
            load_state=learner.load,
            state_version=learner.state_version,
            use_snapshot=snapshot,
        )
        times.append((time.perf_counter() - started) * 1000)
    store.close()
    return round(statistics.median(times), 2)


def _resume_and_replay(
    folder: Path,
    learner: LearnerFold[Any],
    start: StartMaker,
    make: ExchangeMaker,
    lengths: Sequence[int],
    every: int,
) -> dict[str, Any]:
    url = f"sqlite:///{folder / 'resume.db'}"
    tail = every - 5  # the most a snapshot can lag: just under one snapshot interval
    with_snapshot: dict[str, float] = {}
    without: dict[str, float] = {}
    for length in lengths:
        _build_log(url, f"bench/{length}", length, tail, learner, start, make)
        with_snapshot[str(length)] = _resume_ms(url, f"bench/{length}", learner, True)
        without[str(length)] = _resume_ms(url, f"bench/{length}", learner, False)
    store = open_store(url)
    started = time.perf_counter()
    events = [r.event for r in store.read(f"bench/{max(lengths)}")]
    read_s = time.perf_counter() - started
    store.close()
    started, state = time.perf_counter(), learner.initial
    for event in events:
        state = learner.evolve(state, event)
    fold_s = time.perf_counter() - started
    return {
        "resume_ms": with_snapshot,
        "resume_ms_no_snapshot": without,
        "resume_tail_events": tail,
        "snapshot_every": every,
        "replay_events_per_s": round(len(events) / fold_s),
        "read_decode_events_per_s": round(len(events) / read_s),
    }


def _print_table(result: dict[str, Any]) -> None:
    print(f"event store bench ({result['backend']}, fold: {result['fold']})")
    print(f"  events per exchange      {result['events_per_exchange']}")
    for sync in ("full", "normal"):
        print(
            f"  append, synchronous={sync.upper():<6} {result[f'exchanges_per_s_{sync}']:>9} "
            f"exchanges/s  {result[f'events_per_s_{sync}']:>9} events/s"
        )
    for length, ms in result["resume_ms"].items():
        print(
            f"  resume {length:>7} events    {ms:>8} ms with snapshot "
            f"(tail {result['resume_tail_events']}), "
            f"{result['resume_ms_no_snapshot'][length]:>9} ms without"
        )
    print(f"  replay (fold)            {result['replay_events_per_s']:>9} events/s")
    print(f"  read + decode            {result['read_decode_events_per_s']:>9} events/s")


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="showme bench store", description=__doc__)
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--lengths", type=int, nargs="+", default=[1000, 10000, 100000])
    args = parser.parse_args(argv)
    result = run_store_bench(lengths=args.lengths)
    if args.json:
        print(json.dumps(result))
    else:
        _print_table(result)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
