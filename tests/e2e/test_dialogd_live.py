"""dialogd stays live while the robot thinks (real dialogd, Zenoh loopback, a real SQLite
file): a Connect Four move searched 12 plies deep (about 40 s in full) runs off the command
path with a time limit, another learner's commands are answered meanwhile, the searching
learner's own are refused as `busy`, and the move that time cut short replays exactly.
Any other slow command of one learner holds up no other learner either. A dialogd whose
store lease is taken stops serving at once."""

from __future__ import annotations

import threading
import time
from datetime import UTC, datetime, timedelta
from pathlib import Path

from sqlalchemy import update

from showme.bus import Bus, BusError, wait_alive
from showme.clients.bench.store import LEARNER, RealExchanges, start
from showme.clients.bench.store_logs import build_log
from showme.clients.evaluation.sessions import PAPER_DEMONSTRATIONS, run_session
from showme.schema.events import MovePlayed
from showme.schema.wire import (
    GameView,
    GetGame,
    GetPending,
    ListSessions,
    PendingQuestion,
    ReadStream,
    SessionInfo,
    SessionList,
    StartGame,
    StartSession,
    StreamEvents,
    decode,
)
from showme.service.daemon.serving import lane_of
from showme.service.sessions.ports import CountingSessionIds
from showme.service.store import open_store
from showme.service.store import tables as t
from showme.service.store.leases import DAEMON_LEASE
from tests.e2e.conftest import Processes, export_and_replay, until

MOVE_TIME_S = 6.0
PROMPT_S = 2.0
"""What 'at once' means on a loaded two-core machine (the search alone took 40 s before)."""


def _two_learners(db: Path) -> None:
    store = open_store(f"sqlite:///{db}")
    try:
        for learner in ("ada", "bob"):
            run_session("connect4", "scripted", 0, script=PAPER_DEMONSTRATIONS, learner=learner,
                        store=store, ids=CountingSessionIds(f"{learner}.s"))  # fmt: skip
    finally:
        store.close()


def _start_game(client: Bus, replies: list[object]) -> None:
    """ada's next game at depth 12, whose first move is the robot's; its reply kept."""
    start = StartGame(learner="ada", depth=12)
    try:
        replies.append(client.expect(client.keys.dialogd("game-start"), start, GameView, 60))
    except BusError as error:
        replies.append(error)


def _timed(call: object) -> float:
    began = time.monotonic()
    assert callable(call)
    call()
    return time.monotonic() - began


def test_a_long_search_holds_up_nobody_else(procs: Processes, client: Bus, tmp_path: Path) -> None:
    db_file = tmp_path / "events.db"
    _two_learners(db_file)
    db = f"sqlite:///{db_file}"
    procs.dialogd("--no-robot", "--db", db, "--move-time", str(MOVE_TIME_S))
    assert wait_alive(client, client.keys.alive("dialogd"), 20)
    replies: list[object] = []
    began = time.monotonic()
    game = threading.Thread(target=_start_game, args=(client, replies))
    game.start()
    time.sleep(1.0)  # the robot thinks over its first move
    listed = _timed(
        lambda: client.expect(client.keys.dialogd("list"), ListSessions(learner="bob"), SessionList)
    )
    assert listed < PROMPT_S, f"ListSessions waited {listed:.1f} s behind another's search"
    opening = StartSession(learner="bob", policy="best", seed=1)
    info = client.expect(client.keys.dialogd("start"), opening, SessionInfo)
    pending = GetPending(session_id=info.session_id)
    asked = _timed(lambda: client.expect(client.keys.dialogd("pending"), pending, PendingQuestion))
    assert asked < PROMPT_S
    try:
        client.request(client.keys.dialogd("game"), GetGame(learner="ada"))
        raise AssertionError("a command of the searching learner was applied during its search")
    except BusError as error:
        assert error.reply is not None and error.reply.code == "busy", error
    assert time.monotonic() - began < MOVE_TIME_S, "the checks above ran after the search"
    game.join(timeout=60)
    view = replies[0]
    assert isinstance(view, GameView) and view.waiting == "move"
    (robot,) = [m for m in view.moves if isinstance(m, MovePlayed) and m.by == "robot"]
    assert robot.depth is not None and robot.depth < 12  # time cut it short, and says so
    took = time.monotonic() - began
    assert MOVE_TIME_S - 1 < took < MOVE_TIME_S + 10, f"the search took {took:.1f} s"
    until(lambda: client.expect(client.keys.dialogd("game"), GetGame(learner="ada"), GameView))
    export_and_replay(db, "ada", tmp_path)  # the cut move is the one its depth makes


def test_a_dialogd_that_loses_its_lease_stops_serving_at_once(
    procs: Processes, client: Bus, tmp_path: Path
) -> None:
    """Another host's dialogd took the store (the lease is renewed on its own thread, so
    only a stalled process ever loses it): this one withdraws and exits, in one line."""
    db = f"sqlite:///{tmp_path / 'taken.db'}"
    dialogd = procs.dialogd("--no-robot", "--db", db)
    assert wait_alive(client, client.keys.alive("dialogd"), 20)
    store = open_store(db)
    try:
        later = datetime.now(UTC) + timedelta(seconds=60)
        with store.engine.begin() as conn:  # type: ignore[attr-defined]
            taken = update(t.leases).where(t.leases.c.name == DAEMON_LEASE)
            conn.execute(taken.values(holder="dialogd@elsewhere:1:abcdef", expires_at=later))
    finally:
        store.close()
    code = dialogd.wait(timeout=15)
    assert code == 1
    assert not client.is_alive(client.keys.alive("dialogd"), timeout=1.0)
    lines = (tmp_path / "dialogd.log").read_text().strip().splitlines()
    assert lines[-1].startswith("dialogd: stopped serving: ") and "elsewhere" in lines[-1]
    assert not any("Traceback" in line for line in lines)


def _rss_mib(pid: int) -> float:
    status = Path(f"/proc/{pid}/status").read_text()
    return int(next(x for x in status.splitlines() if x.startswith("VmRSS:")).split()[1]) / 1024


def test_a_flood_of_large_queries_is_refused_before_it_is_queued(
    procs: Processes, client: Bus, tmp_path: Path
) -> None:
    """300 queries of 1 MiB while the robot thinks: each is refused `too_large` at once,
    and dialogd's memory stays where it was (they queued behind the search before)."""
    db_file = tmp_path / "events.db"
    _two_learners(db_file)
    dialogd = procs.dialogd("--no-robot", "--db", f"sqlite:///{db_file}", "--move-time", "20")
    assert wait_alive(client, client.keys.alive("dialogd"), 20)
    threading.Thread(target=_start_game, args=(client, []), daemon=True).start()
    time.sleep(1.0)
    before = _rss_mib(dialogd.pid)
    payload = b"x" * (1 << 20)
    codes: list[str] = []

    def send() -> None:
        for reply in client.session.get(client.keys.dialogd("list"), payload=payload, timeout=15):
            answer = decode(bytes(reply.ok.payload.to_bytes())) if reply.ok else None
            codes.append(getattr(answer, "code", "no reply"))

    senders = [threading.Thread(target=send) for _ in range(300)]
    began = time.monotonic()
    for sender in senders:
        sender.start()
    peak = before
    while any(s.is_alive() for s in senders):
        peak = max(peak, _rss_mib(dialogd.pid))
        time.sleep(0.05)
    assert codes == ["too_large"] * 300
    assert time.monotonic() - began < 15, "the refusals waited for the search"
    assert peak - before < 100, f"dialogd grew from {before:.0f} to {peak:.0f} MiB"


def test_a_slow_command_holds_up_no_other_learner(
    procs: Processes, client: Bus, tmp_path: Path
) -> None:
    """One learner's long log read back (seconds of work in dialogd) while another
    learner's command is asked: that one is answered at once, not after the read (one
    worker applied every command in turn before)."""
    db_file = tmp_path / "events.db"
    long, other = "long", "bob"
    assert lane_of(long) != lane_of(other)  # the two are applied on different lanes
    build_log(f"sqlite:///{db_file}", long, 12_000, 100, LEARNER, start, RealExchanges())
    procs.dialogd("--no-robot", "--db", f"sqlite:///{db_file}")
    assert wait_alive(client, client.keys.alive("dialogd"), 20)
    reading: list[float] = []

    def read_long() -> None:
        began = time.monotonic()
        client.expect(client.keys.dialogd("stream"), ReadStream(learner=long), StreamEvents, 120)
        reading.append(time.monotonic() - began)

    reader = threading.Thread(target=read_long)
    reader.start()
    time.sleep(0.3)  # the read is under way in dialogd
    listing = ListSessions(learner=other)
    listed = _timed(lambda: client.expect(client.keys.dialogd("list"), listing, SessionList, 120))
    reader.join(timeout=150)
    assert reading, "the long read got no reply"
    assert reading[0] > 1.0, f"the read took only {reading[0]:.2f} s: no slow command to test"
    assert listed < reading[0] / 3, f"bob waited {listed:.2f} s of a {reading[0]:.2f} s read"
