"""Independent simulated runs on every core: one call for eval and for train-policy.

Each run (a session, an episode of the environment) is a pure function of its arguments
and seed, so it can run in any process: `run_all` hands the runs to a pool of worker
processes, each with its own sessions, and gives the results back in the order of the
arguments, so a run with N workers returns what one worker returns, seed for seed. One
worker runs everything in this process, with no pool at all.

Workers are forked where the system can: a worker then starts at once with what this
process has imported and cached (a fork server or a fresh interpreter costs seconds of
imports per pool, more than a short evaluation takes). Of this process's threads (a
progress bar's) a child has none running, and it touches none of their locks.
"""

from __future__ import annotations

import argparse
import multiprocessing
import os
import signal
from collections.abc import Callable, Iterable, Sequence
from typing import TypeVar

A = TypeVar("A")
R = TypeVar("R")


WARM_SHARE = 8
"""One run in this many goes in this process before the pool forks: runs share caches
(sessions of one game ask the same questions in the same states, `dialog/memo.py`), and
forked workers then start with them warm instead of each filling its own."""


def machine_cores() -> int:
    """The cores this process may run on (the default number of workers)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        return os.cpu_count() or 1


def worker_count(value: str) -> int:
    """A number of workers from the command line: 1 or more (an argparse type)."""
    try:
        count = int(value)
    except ValueError:
        count = 0
    if count < 1:
        raise argparse.ArgumentTypeError(f"{value!r} is not a number of workers (1 or more)")
    return count


def run_all(
    run: Callable[[A], R],
    arguments: Iterable[A],
    workers: int,
    progress: Callable[[], None] | None = None,
) -> list[R]:
    """`[run(a) for a in arguments]`, on `workers` processes; `progress()` after each run.
    `run` must be a module-level function (a worker finds it by name)."""
    todo: Sequence[A] = list(arguments)
    if workers < 1:
        raise ValueError(f"workers must be 1 or more, not {workers}")
    results: list[R] = []
    here = len(todo) if workers == 1 else len(todo) // WARM_SHARE
    for argument in todo[:here]:
        results.append(run(argument))
        if progress:
            progress()
    rest = todo[here:]
    if not rest:
        return results
    method = "fork" if "fork" in multiprocessing.get_all_start_methods() else "spawn"
    chunk = max(1, len(rest) // (workers * 16))  # fewer messages, and progress still moves
    pool = multiprocessing.get_context(method).Pool(
        min(workers, len(rest)), initializer=_default_signals
    )
    try:
        for result in pool.imap(run, rest, chunksize=chunk):
            results.append(result)
            if progress:
                progress()
        # Workers that finished are let go, not terminated: a forked worker keeps the
        # parent's signal handlers (a test runner turns SIGTERM into an exception), and one
        # terminated while it waits for work could hold the pool's join forever.
        pool.close()
    except BaseException:
        pool.terminate()
        raise
    finally:
        pool.join()
    return results


def _default_signals() -> None:
    """A worker stops when told to: SIGTERM does what it does by default, whatever handler
    the parent had when it forked; Ctrl-C is the parent's to handle."""
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
