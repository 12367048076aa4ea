"""Probe a real dialogd process for liveness: how long other commands wait while one
learner's move is searched, and how its memory grows under a flood of large queries.

    python tools/dialogd_probe.py search [--move-time S] [--depth 12] [--json]
    python tools/dialogd_probe.py flood [--count 1500] [--mib 1] [--json]
    ... --dialogd-python /other/checkout/.venv/bin/python   (the same probe on other code)

`search` teaches two learners in a scratch SQLite file, starts dialogd on it, asks for a
Connect Four game of one learner at `--depth` and, while the robot thinks, times a
`ListSessions` and a `StartSession` of the other learner (each waits at most 120 s).
`flood` sends `--count` queries of `--mib` MiB at once while a game of `--depth` is
searched (0: none) and reads dialogd's resident memory (/proc) before, at its peak and
after, and how each query was answered.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

from showme.bus import Bus, BusError, wait_alive, zenoh_config
from showme.clients.simulated.sessions import PAPER_DEMONSTRATIONS, run_session
from showme.schema.wire import ListSessions, StartGame, StartSession, decode
from showme.service.sessions.ports import CountingSessionIds
from showme.service.store import open_store
from showme.stack import endpoint, free_port

WAIT_S = 120.0


def _teach(db: str, learners: tuple[str, ...]) -> None:
    store = open_store(db)
    try:
        for name in learners:
            ids = CountingSessionIds(f"{name}.s")
            run_session("connect4", "scripted", 0, script=PAPER_DEMONSTRATIONS, learner=name,
                        store=store, ids=ids)  # fmt: skip
    finally:
        store.close()


def _rss_mib(pid: int) -> float:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
    raise RuntimeError(f"no VmRSS for {pid}")


def _timed(bus: Bus, command: str, message: Any) -> float:
    began = time.monotonic()
    try:
        bus.request(bus.keys.dialogd(command), message, timeout=WAIT_S)
    except BusError as error:
        print(f"{command}: {error}", file=sys.stderr)
    return round((time.monotonic() - began) * 1e3, 1)


def probe_search(bus: Bus, depth: int) -> dict[str, Any]:
    quiet = {"list_ms": _timed(bus, "list", ListSessions(learner="bob"))}

    def play() -> None:
        quiet["game_ms"] = _timed(bus, "game-start", StartGame(learner="ada", depth=depth))

    game = threading.Thread(target=play)
    game.start()
    time.sleep(1.0)
    during = {
        "list_ms": _timed(bus, "list", ListSessions(learner="bob")),
        "start_ms": _timed(bus, "start", StartSession(learner="bob", seed=1)),
    }
    game.join()
    return {"quiet": {"list_ms": quiet["list_ms"]}, "game_ms": quiet["game_ms"], "during": during}


def probe_flood(bus: Bus, pid: int, count: int, mib: float, depth: int) -> dict[str, Any]:
    """The flood comes while a game of `depth` is searched (0: none), as it did when a
    search held up dialogd's only worker."""
    if depth:
        start = StartGame(learner="ada", depth=depth)
        threading.Thread(target=_timed, args=(bus, "game-start", start), daemon=True).start()
        time.sleep(1.0)
    payload = b"x" * int(mib * 1024 * 1024)
    before = _rss_mib(pid)
    refused: dict[str, int] = {}
    lock = threading.Lock()

    def one() -> None:
        for reply in bus.session.get(bus.keys.dialogd("list"), payload=payload, timeout=WAIT_S):
            code = "error" if reply.ok is None else decode(bytes(reply.ok.payload.to_bytes()))
            with lock:
                key = getattr(code, "code", str(code))
                refused[key] = refused.get(key, 0) + 1

    threads = [threading.Thread(target=one) for _ in range(count)]
    for thread in threads:
        thread.start()
    peak = before
    while any(thread.is_alive() for thread in threads):
        peak = max(peak, _rss_mib(pid))
        time.sleep(0.05)
    return {"rss_before_mib": round(before, 1), "rss_peak_mib": round(peak, 1),
            "rss_after_mib": round(_rss_mib(pid), 1), "replies": refused}  # fmt: skip


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="dialogd_probe", description=__doc__.split("\n")[0])
    parser.add_argument("probe", choices=("search", "flood"))
    parser.add_argument("--depth", type=int, default=12)
    parser.add_argument("--move-time", type=float, help="dialogd --move-time (if it takes one)")
    parser.add_argument("--count", type=int, default=1500)
    parser.add_argument("--mib", type=float, default=1.0)
    parser.add_argument("--dialogd-python", default=sys.executable)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    port = free_port()
    with tempfile.TemporaryDirectory(prefix="probe-") as scratch:
        db = f"sqlite:///{scratch}/events.db"
        _teach(db, ("ada", "bob"))
        extra = ["--move-time", str(args.move_time)] if args.move_time else []
        cmd = [args.dialogd_python, "-m", "showme.service.daemon.dialogd", "--listen",
               endpoint(port), "--no-robot", "--db", db, *extra]  # fmt: skip
        dialogd = subprocess.Popen(cmd, stderr=subprocess.DEVNULL)
        bus = Bus.open(zenoh_config(connect=[endpoint(port)]))
        try:
            if not wait_alive(bus, bus.keys.alive("dialogd"), 30):
                raise SystemExit("dialogd_probe: dialogd did not come up")
            if args.probe == "search":
                result = probe_search(bus, args.depth)
            else:
                result = probe_flood(bus, dialogd.pid, args.count, args.mib, args.depth)
        finally:
            bus.close()
            dialogd.terminate()
            dialogd.wait(timeout=30)
    print(json.dumps(result) if args.json else json.dumps(result, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
