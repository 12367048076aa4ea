"""The robot's move searches, away from dialogd's command path.

A search runs in a worker process (the engine's thread goes on with every other learner's
commands, and a process, unlike a thread, does not take the interpreter from them), with a
time limit: iterative deepening plays the best move of the deepest depth it finished, and
the move records that depth so that replay searches exactly as deep. While a learner's
move is searched its own commands are refused as `busy` (its order kept); when the move is
found, dialogd is told through `on_found` and takes the command up again.
"""

from __future__ import annotations

import logging
import multiprocessing
import os
import threading
import time
from collections.abc import Callable
from concurrent.futures import Future, ProcessPoolExecutor

from showme.service.knowledge.learner import LearnerState
from showme.service.play.decide import robot_move_within
from showme.service.play.position import Move

log = logging.getLogger("dialogd")
MOVE_TIME_S = 10.0
"""How long the robot may think over one move (a game client waits 30 s for a reply)."""
SEARCH_WORKERS = 2
MOST_SEARCHES = 8
"""Searches waiting or running at once; a learner beyond them is told `busy`."""

Found = tuple[Move, int | None]


def search_within(state: LearnerState, seconds: float) -> Found:
    """The robot's move in `state`, searched for at most about `seconds` (in a worker)."""
    deadline = time.monotonic() + seconds
    return robot_move_within(state, lambda: time.monotonic() >= deadline)


PARENT_CHECK_S = 1.0


def _leave_with_parent(parent: int) -> None:
    """A worker ends when dialogd is gone: a SIGKILLed dialogd cannot end its workers, and
    an idle worker would wait on its queue for ever (its parent's pid is checked each
    second, on a thread of its own)."""

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(PARENT_CHECK_S)
        os._exit(0)

    threading.Thread(target=watch, name="parent-watch", daemon=True).start()


class SearchesFull(Exception):
    """As many searches as dialogd takes are waiting or running."""


class BackgroundSearches:
    """`RobotMoves` for dialogd: a move not yet found is searched in a worker process
    (None is returned), and found the next time the same state asks for it."""

    def __init__(self, on_found: Callable[[str], None], move_time_s: float = MOVE_TIME_S):
        self.on_found, self.move_time_s = on_found, move_time_s
        self._lock = threading.Lock()
        self._running: dict[str, int] = {}
        """The learners being searched for, with their stream version."""
        self._found: dict[str, tuple[int, Found | BaseException]] = {}
        self._pool: ProcessPoolExecutor | None = None

    def move(self, state: LearnerState) -> Found | None:
        with self._lock:
            found = self._found.pop(state.learner, None)
            if found is not None and found[0] == state.version:
                if isinstance(found[1], BaseException):
                    raise found[1]
                return found[1]
            if state.learner in self._running:
                return None
            if len(self._running) >= MOST_SEARCHES:
                raise SearchesFull(f"the robot is choosing moves for {MOST_SEARCHES} learners")
            self._running[state.learner] = state.version
            pool = self._pool = self._pool or self._new_pool()
        future = pool.submit(search_within, state, self.move_time_s)
        future.add_done_callback(lambda done: self._done(state, done))
        return None

    def searching(self, learner: str) -> bool:
        with self._lock:
            return learner in self._running

    def _done(self, state: LearnerState, future: Future[Found]) -> None:
        if future.cancelled():  # dialogd is stopping
            return
        error = future.exception()
        if error is not None:
            log.error("the search for %r failed: %s", state.learner, error)
        with self._lock:
            self._running.pop(state.learner, None)
            self._found[state.learner] = (state.version, error or future.result())
        self.on_found(state.learner)

    @staticmethod
    def _new_pool() -> ProcessPoolExecutor:
        # spawn, not fork: dialogd's Zenoh and store threads must not be copied mid-flight.
        context = multiprocessing.get_context("spawn")
        return ProcessPoolExecutor(
            max_workers=SEARCH_WORKERS,
            mp_context=context,
            initializer=_leave_with_parent,
            initargs=(os.getpid(),),
        )

    def close(self) -> None:
        """Stop the searches: dialogd answers none of them any more, so nothing is lost."""
        if self._pool is None:
            return
        # The pool would wait for a running search at exit (up to its time limit), and the
        # executor has no public way to end a worker: its processes are ended here.
        workers = list(self._pool._processes.values())
        self._pool.shutdown(wait=False, cancel_futures=True)
        for worker in workers:
            worker.terminate()
