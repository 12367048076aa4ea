"""An in-process session leaves nothing to the cycle collector: its engine, store and
events, and the searches of its questions and demonstrations, are freed as soon as
nothing holds them (an evaluation runs thousands; the collector's passes over every kept
object were a tenth of `showme eval`)."""

from __future__ import annotations

import gc

import pytest

from showme.clients.simulated.sessions import run_session


@pytest.mark.slow
@pytest.mark.parametrize(("game", "policy"), [("connect4", "best"), ("gobblet", "semi-random")])
def test_a_session_leaves_no_garbage_in_cycles(game: str, policy: str) -> None:
    run_session(game, policy, 101)  # what is kept for good (caches) is kept by now
    gc.collect()
    gc.set_debug(gc.DEBUG_SAVEALL)
    try:
        for seed in range(3):
            run_session(game, policy, seed + 1)
        gc.collect()
        left = [type(o).__name__ for o in gc.garbage]
    finally:
        gc.set_debug(0)
        gc.garbage.clear()
    assert left == []
