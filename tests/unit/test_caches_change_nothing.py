"""The caches of the pure core change no dialog: a session run with every one of them
bypassed asks the same questions, hears the same answers and folds the same beliefs as
the same session run with them.

The core keeps what it works out by value (`functools` caches over boards, patterns and
games; `memo.DECIDED`, the questions decided per knowledge; `memo.PerQuestion`, what is
worked out per question object). A cache is only correct while what it is keyed by is
everything its function reads; a key that misses something shows here as a dialog that
differs once the cache is gone.
"""

from __future__ import annotations

import functools
import sys
from typing import Any

import pytest

from showme.clients.simulated.sessions import run_session
from showme.schema.events import Event
from showme.service.dialog.memo import DecidedQuestions, PerQuestion

CORE = ("showme.service.knowledge.", "showme.service.dialog.", "showme.service.play.")
SESSIONS = [
    ("tictactoe", "best", 1, 0.0),
    ("tictactoe-4x4", "best", 2, 0.2),
    ("connect4", "visual", 1, 0.0),
    ("gobblet", "semi-random", 3, 0.0),
    ("quarto", "learned", 1, 0.1),
]


def _dialog(events: list[Event]) -> list[dict[str, Any]]:
    """The events without what is measured (how long an answer took)."""
    return [e.model_dump(mode="json", exclude={"timings"}) for e in events]


def _bypass_every_cache(monkeypatch: pytest.MonkeyPatch) -> int:
    """Every reference to a cached function of the core made the plain function, and
    every kept-question memory made to keep nothing; how many caches that was."""
    cached = {}
    memories = set()
    for name, module in list(sys.modules.items()):
        if not name.startswith("showme."):
            continue
        for attr, value in list(vars(module).items()):
            wrapped = getattr(value, "__wrapped__", None)
            if (
                wrapped is not None
                and hasattr(value, "cache_clear")
                and getattr(wrapped, "__module__", "").startswith(CORE)
            ):
                cached[id(value)] = value
                monkeypatch.setattr(module, attr, wrapped)
            elif isinstance(value, DecidedQuestions | PerQuestion):
                memories.add(id(value))
                monkeypatch.setattr(value, "size", 0)
                value._kept.clear()
    return len(cached) + len(memories)


@pytest.mark.slow
@pytest.mark.parametrize(("game", "policy", "seed", "noise"), SESSIONS)
def test_a_session_without_caches_is_the_session_with_them(
    game: str, policy: str, seed: int, noise: float, monkeypatch: pytest.MonkeyPatch
) -> None:
    cached = _dialog(run_session(game, policy, seed, noise=noise).events)
    again = _dialog(run_session(game, policy, seed, noise=noise).events)  # caches warm now
    assert again == cached
    assert _bypass_every_cache(monkeypatch) > 20
    uncached = _dialog(run_session(game, policy, seed, noise=noise).events)
    assert len(uncached) > 10 and uncached == cached


def test_bypassing_reaches_the_caches_functions_call_each_other_through() -> None:
    """A cached function is found under every name a module holds it by, so a function
    that calls another through its module's global name calls the plain one."""
    from showme.service.knowledge import denotation

    with pytest.MonkeyPatch.context() as patch:
        _bypass_every_cache(patch)
        assert not hasattr(denotation._denote, "cache_clear")
    assert isinstance(denotation._denote, functools._lru_cache_wrapper)
