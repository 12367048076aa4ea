"""Record the regression logs under `tests/data/`, through the real store.

    python tools/regressions.py tests/data

re-records them all when a change in behaviour is intended (then commit the new logs).
Each log is a real session (or a learner of several) written to a scratch SQLite store
and exported as JSON Lines exactly as stored; the test suite replays every one through
the current code and fails with the first divergence.
"""

from __future__ import annotations

import contextlib
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

from showme.clients.evaluation.sessions import PAPER_DEMONSTRATIONS, run_session
from showme.clients.simulated.teacher import SimulatedTeacher, simulated_teacher
from showme.schema.acts import TeacherAct
from showme.schema.game import game_spec
from showme.schema.wire import AskQuestion
from showme.service.sessions.ports import CountingSessionIds
from showme.service.store import EventStore, open_store
from showme.service.store.jsonl import export_jsonl


@dataclass(frozen=True)
class Case:
    name: str
    game: str
    policy: str
    seed: int
    noise: float = 0.0
    script: tuple[tuple[int, ...], ...] = ()
    interruptions: tuple[int, ...] = ()  # stop after this many exchanges, then resume
    teacher: str = "sim"


CASES = (
    Case("paper-example", "connect4", "scripted", 0, script=PAPER_DEMONSTRATIONS),
    Case("best-connect4", "connect4", "best", 1),
    Case("best-tictactoe", "tictactoe", "best", 1),
    Case("best-gobblet", "gobblet", "best", 1),
    Case("best-quarto", "quarto", "best", 1),
    Case("noisy-semi-random-connect4", "connect4", "semi-random", 4, noise=0.2),
    Case("resumed-twice-connect4", "connect4", "semi-random", 2, interruptions=(3, 4)),
    Case("best-connect4-straight", "connect4-straight", "best", 1),
    Case("yes-connect4-straight", "connect4-straight", "best", 1, teacher="yes"),
)


class Interrupted(Exception):
    """The recording process "dies" here: after a commit, before the next answer."""


class DiesAfter:
    """The simulated teacher, until it has answered `count` questions."""

    def __init__(self, teacher: SimulatedTeacher, count: int | None) -> None:
        self.teacher, self.count, self.kind = teacher, count, teacher.kind

    def answer(self, ask: AskQuestion) -> TeacherAct:
        if self.count is not None and self.count <= 0:
            raise Interrupted
        if self.count is not None:
            self.count -= 1
        return self.teacher.answer(ask)

    def notice(self, text: str) -> None:
        self.teacher.notice(text)


def _run(store: EventStore, case: Case) -> None:
    """Teach the case's learner through the session engine; at each interruption stop
    right after a commit (as if the process died there) and resume from the store with a
    new engine, as the next process would."""
    spec = game_spec(case.game)
    for stop_after in [*case.interruptions, None]:
        teacher = simulated_teacher(case.teacher, spec, case.seed, case.noise, case.script)
        with contextlib.suppress(Interrupted):
            run_session(
                case.game,
                case.policy,
                case.seed,
                teacher=DiesAfter(teacher, stop_after),
                noise=case.noise,
                learner=case.name,
                store=store,
                ids=CountingSessionIds(prefix=f"{case.name}-"),
            )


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
