"""Record the regression logs under `tests/data/`, through the real store.

    python tools/regressions.py tests/data

re-records them all when a change in behaviour is intended (then commit the new logs).
Each log is a real session (or a learner of several) written to a scratch SQLite store
and exported as JSON Lines exactly as stored; the test suite replays every one through
the current code and fails with the first divergence.
"""

from __future__ import annotations

import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from showme.clients.presentation.session_report import PAPER_DEMONSTRATIONS
from showme.clients.simulated.teacher import SimulatedTeacher
from showme.schema.game import game_spec
from showme.service.store import open_store
from showme.service.store.jsonl import export_jsonl
from showme.service.teaching import begin, load_learner, teach


@dataclass(frozen=True)
class Case:
    name: str
    game: str
    policy: str
    seed: int
    noise: float = 0.0
    script: tuple[tuple[int, ...], ...] = ()
    interruptions: tuple[int, ...] = ()  # stop after this many exchanges, then resume


CASES = (
    Case("paper-example", "connect4", "scripted", 0, script=PAPER_DEMONSTRATIONS),
    Case("best-connect4", "connect4", "best", 1),
    Case("best-tictactoe", "tictactoe", "best", 1),
    Case("best-gobblet", "gobblet", "best", 1),
    Case("best-quarto", "quarto", "best", 1),
    Case("noisy-semi-random-connect4", "connect4", "semi-random", 4, noise=0.2),
    Case("resumed-twice-connect4", "connect4", "semi-random", 2, interruptions=(3, 4)),
)


def _run(store: Any, case: Case) -> None:
    """Teach the case's learner; at each interruption stop right after a commit (as if the
    process died there) and resume from the store, as the next process would."""
    spec = game_spec(case.game)
    params = {"p_u": 1.0, "noise": case.noise}
    stops = [*case.interruptions, None]
    for stop_after in stops:
        learner = load_learner(store, case.name, case.game)
        begin(
            store,
            learner,
            name=case.name,
            game=case.game,
            policy=case.policy,
            seed=case.seed,
            params=params,
            teacher="sim",
            session_id=f"{case.name}-1",
        )
        teacher = SimulatedTeacher(spec, seed=case.seed, noise=case.noise, script=case.script)
        for count, _ in enumerate(teach(store, learner, teacher), start=1):
            if count == stop_after:
                break


def record(folder: Path) -> list[Path]:
    folder.mkdir(parents=True, exist_ok=True)
    written = []
    with tempfile.TemporaryDirectory() as scratch:
        store = open_store(f"sqlite:///{Path(scratch) / 'record.db'}")
        for case in CASES:
            _run(store, case)
            path = folder / f"{case.name}.jsonl"
            with path.open("w") as out:
                export_jsonl(store, out, stream_id=case.name)
            written.append(path)
        store.close()
    return written


if __name__ == "__main__":
    target = Path(sys.argv[1] if len(sys.argv) > 1 else "tests/data")
    for path in record(target):
        print(f"recorded {path}")
