"""Independent simulated runs on every core: one call for eval and for train-policy.

Each run (a session, an episode of the environment) is a pure function of its arguments
and seed, so it can run in any process: `run_all` hands the runs to a pool of worker
processes, each with its own sessions, and gives the results back in the order of the
arguments, so a run with N workers returns what one worker returns, seed for seed. One
worker runs everything in this process, with no pool at all.

The pool starts its workers from a fork server that has imported the simulated clients
once: a worker costs a fork, not an import of the whole package, and no worker inherits
this process's threads (the progress bar's among them).
"""

from __future__ import annotations

import argparse
import multiprocessing
import os
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from typing import TypeVar

A = TypeVar("A")
R = TypeVar("R")

PRELOAD = ["showme.clients.simulated.evaluate", "showme.clients.simulated.train_policy"]
"""What the fork server imports before it forks a worker (the heavy part of a worker)."""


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
    if workers == 1 or len(todo) <= 1:
        results = []
        for argument in todo:
            results.append(run(argument))
            if progress:
                progress()
        return results
    context = multiprocessing.get_context("forkserver")
    context.set_forkserver_preload(PRELOAD)
    found: dict[int, R] = {}
    with ProcessPoolExecutor(min(workers, len(todo)), mp_context=context) as pool:
        futures = {pool.submit(run, argument): index for index, argument in enumerate(todo)}
        try:
            for future in as_completed(futures):
                found[futures[future]] = future.result()
                if progress:
                    progress()
        except BaseException:  # a run failed, or Ctrl-C: the rest are not worth waiting for
            pool.shutdown(wait=False, cancel_futures=True)
            raise
    return [found[index] for index in range(len(todo))]
