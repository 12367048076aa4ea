"""`showme bench memory`: dialogd's resident memory as sessions go through it.

A real dialogd (a process, `--no-robot`, a scratch SQLite store) serves N whole Connect
Four sessions, each for a learner of its own, answered by the simulated teacher over
Zenoh. Its RSS is read from /proc after 100 sessions and after N: finished sessions leave
dialogd's memory and its caches are bounded, so the two should be within 10%.
"""

from __future__ import annotations

import json
from pathlib import Path

from rich.progress import Progress

from showme.bus import Bus, wait_alive, zenoh_config
from showme.clients.simulated.teacher import SimulatedTeacher
from showme.schema.game import CONNECT4
from showme.schema.wire import (
    AnswerQuestion,
    GetPending,
    PendingQuestion,
    SessionInfo,
    StartSession,
)
from showme.stack import running_stack


def rss_mib(pid: int) -> float:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return round(int(line.split()[1]) / 1024, 1)
    raise RuntimeError(f"no VmRSS for process {pid}")


def _one_session(bus: Bus, index: int) -> None:
    start = StartSession(learner=f"mem-{index}", game="connect4", policy="best", seed=index)
    info = bus.expect(bus.keys.dialogd("start"), start, SessionInfo)
    teacher = SimulatedTeacher(CONNECT4, seed=index)
    while True:
        pending = bus.expect(
            bus.keys.dialogd("pending"), GetPending(session_id=info.session_id), PendingQuestion
        )
        ask = pending.question
        if ask is None:
            return
        answer = AnswerQuestion(
            correlation_id=ask.correlation_id,
            session_id=info.session_id,
            answer=teacher.answer(ask),
        )
        bus.request(bus.keys.dialogd("answer"), answer)


def bench_memory(sessions: int, as_json: bool) -> int:
    checkpoints = sorted({min(100, sessions), sessions})
    rss: dict[str, float] = {}
    with running_stack(robot=False, dialogd_args=["--db", "memory:"]) as stack:
        dialogd_pid = stack.procs[0].pid
        bus = Bus.open(zenoh_config(connect=[stack.endpoint]))
        try:
            if not wait_alive(bus, bus.keys.alive("dialogd"), 60):
                raise SystemExit("showme bench memory: dialogd did not come up")
            rss["0"] = rss_mib(dialogd_pid)
            with Progress(disable=as_json, transient=True) as progress:
                task = progress.add_task("sessions through dialogd", total=sessions)
                for index in range(1, sessions + 1):
                    _one_session(bus, index)
                    progress.advance(task)
                    if index in checkpoints:
                        rss[str(index)] = rss_mib(dialogd_pid)
        finally:
            bus.close()
    low, high = rss[str(checkpoints[0])], rss[str(checkpoints[-1])]
    figures = {
        "sessions": sessions,
        "dialogd_rss_mib": rss,
        "growth_after_first_100": round(high / low - 1, 4),
    }
    if as_json:
        print(json.dumps(figures, indent=2))
    else:
        for key, value in rss.items():
            print(f"dialogd RSS after {key:>5} sessions: {value:7.1f} MiB")
        growth = figures["growth_after_first_100"]
        print(f"growth from {checkpoints[0]} to {sessions} sessions: {growth:+.1%}")
    return 0
