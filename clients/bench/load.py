"""`showme bench load`: N simulated teachers at once, each a process of its own, on one
dialogd, as `showme teach` starts it: without a robot by default (`--robot none`: the
demonstrations are taken as stated), or with robotd beside it (`symbolic`, `pybullet`).
With one robot, teachers who demonstrate at once share its one board, and one teacher's
discs spoil another's demonstration, so a robot measures contention, not capacity.

Each teacher is `showme simteacher` over Zenoh, teaching a learner of its own a whole
Connect Four session and writing its turn round trips (answer sent to next question
received). Reported: how many sessions finished of those started (dialogd's own list),
the teachers' round trips, dialogd's own work on each answered turn and the time the turn
waited in dialogd before its work began (its `--turn-profile`), the round trip of a
trivial command (`GetPending` of no session) before the teachers start and while they
teach, dialogd's peak RSS, and the peak count of established TCP sockets of the processes
of the run. `--mode peer` runs the teachers as Zenoh peers, as every client ran before
client mode was the default, for comparison (docs/performance.md).
"""

from __future__ import annotations

import json
import os
import subprocess
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

from showme.bus import Bus, BusError, wait_alive, zenoh_config
from showme.clients.bench.memory import rss_mib
from showme.schema.wire import GetPending, ListSessions, SessionList
from showme.stack import Stack, running_stack, showme_cmd

WORK_STEPS = ("observe_ms", "decide_ms", "commit_ms", "next_question_ms", "publish_ms")
PEER_CONFIG = '{ mode: "peer", listen: { endpoints: ["tcp/127.0.0.1:0"] }, ' + (
    "scouting: { multicast: { enabled: false } } }"
)
"""The peer mode every client had before (each listens on loopback, gossip links them)."""


def percentile(values: list[float], share: float) -> float | None:
    """The nearest-rank percentile (None for no values)."""
    if not values:
        return None
    ordered = sorted(values)
    return round(ordered[min(len(ordered) - 1, round(share * (len(ordered) - 1)))], 3)


def established_sockets(pids: list[int]) -> int:
    """Established TCP sockets held by these processes: their socket inodes (from
    /proc/PID/fd) that /proc/net/tcp and tcp6 list in state 01. Other processes of the
    host are not counted."""
    inodes: set[str] = set()
    for pid in pids:
        try:
            for fd in os.listdir(f"/proc/{pid}/fd"):
                target = os.readlink(f"/proc/{pid}/fd/{fd}")
                if target.startswith("socket:["):
                    inodes.add(target[8:-1])
        except OSError:  # the process ended meanwhile
            continue
    count = 0
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        try:
            rows = Path(table).read_text().splitlines()[1:]
        except OSError:
            continue
        for row in rows:
            fields = row.split()
            if len(fields) > 9 and fields[3] == "01" and fields[9] in inodes:
                count += 1
    return count


class Sampler:
    """While the teachers run: dialogd's RSS, the sockets, and a trivial command's round
    trip, every `every_s`."""

    def __init__(self, bus: Bus, stack: Stack, teachers: list[subprocess.Popen[str]]) -> None:
        self.bus, self.stack, self.teachers = bus, stack, teachers
        self.stop = threading.Event()
        self.rss: list[float] = []
        self.sockets: list[int] = []
        self.trivial_ms: list[float] = []
        self.trivial_lost = 0

    def run(self, every_s: float = 0.5) -> None:
        dialogd = self.stack.procs[0].pid
        while not self.stop.wait(every_s):
            pids = [p.pid for p in self.stack.procs] + [t.pid for t in self.teachers]
            self.sockets.append(established_sockets([*pids, os.getpid()]))
            self.rss.append(rss_mib(dialogd))
            sample = trivial_round_trip(self.bus)
            if sample is None:
                self.trivial_lost += 1
            else:
                self.trivial_ms.append(sample)


def trivial_round_trip(bus: Bus, timeout: float = 30.0) -> float | None:
    """ms for a command dialogd answers without work (the pending question of no
    session: `unknown_session`); None when no reply came."""
    started = time.perf_counter()
    try:
        bus.request(bus.keys.dialogd("pending"), GetPending(session_id="bench-none"), timeout)
    except BusError as error:
        if error.reply is None:
            return None
    return (time.perf_counter() - started) * 1e3


def _teacher(stack: Stack, index: int, timings: Path, config: Path | None) -> list[str]:
    bus_args = ["--config", str(config), "--connect"] if config else ["--connect"]
    return showme_cmd("simteacher", *bus_args, stack.endpoint, "--learner", f"load-{index}",
                      "--game", "connect4", "--seed", str(index), "--timings",
                      str(timings / f"{index}.json"), "--wait", "120")  # fmt: skip


def bench_load(
    teachers: int, robot: str, mode: str, as_json: bool, lanes: int | None = None
) -> int:
    scratch = tempfile.TemporaryDirectory(prefix="bench-load-")
    folder = Path(scratch.name)
    profile = folder / "turns.json"
    config = None
    if mode == "peer":
        config = folder / "peer.json5"
        config.write_text(PEER_CONFIG)
    dialogd_args = ["--db", "memory:", "--turn-profile", str(profile)]
    if lanes is not None:
        dialogd_args += ["--lanes", str(lanes)]
    robotd_args = ["--symbolic"] if robot == "symbolic" else []
    with running_stack(
        robot=robot != "none", dialogd_args=dialogd_args, robotd_args=robotd_args
    ) as stack:
        bus = Bus.open(zenoh_config(connect=[stack.endpoint], connect_wait_s=60))
        try:
            if not (
                wait_alive(bus, bus.keys.alive("dialogd"), 60)
                and (robot == "none" or wait_alive(bus, bus.keys.alive("robotd"), 120))
            ):
                raise SystemExit("showme bench: the daemons did not come up")
            idle = [t for t in (trivial_round_trip(bus) for _ in range(20)) if t is not None]
            procs: list[subprocess.Popen[str]] = []
            sampler = Sampler(bus, stack, procs)
            watcher = threading.Thread(target=sampler.run, daemon=True)
            watcher.start()
            started = time.perf_counter()
            for index in range(teachers):
                with (folder / f"{index}.err").open("w") as err:
                    procs.append(
                        subprocess.Popen(
                            _teacher(stack, index, folder, config),
                            stdin=subprocess.DEVNULL,
                            stdout=subprocess.DEVNULL,
                            stderr=err,
                            text=True,
                        )
                    )
            for proc in procs:
                proc.wait()
            wall_s = time.perf_counter() - started
            sampler.stop.set()
            watcher.join()
            listing = bus.expect(bus.keys.dialogd("list"), ListSessions(), SessionList, 60)
        finally:
            bus.close()
    steps = json.loads(profile.read_text()) if profile.exists() else []
    trips = [
        ms
        for index in range(teachers)
        if (folder / f"{index}.json").exists()
        for ms, _, _ in json.loads((folder / f"{index}.json").read_text())
    ]
    errors = [(folder / f"{i}.err").read_text() for i in range(teachers)]
    scratch.cleanup()
    ours = [s for s in listing.sessions if s.learner.startswith("load-")]
    work = [sum(s.get(k, 0.0) for k in WORK_STEPS) for s in steps]
    waited = [s.get("receive_ms", 0.0) for s in steps]
    commits = [s.get("commit_ms", 0.0) for s in steps]  # the writer's wait included
    failed = [(i, e.strip().splitlines()[-1:]) for i, e in enumerate(errors) if procs[i].returncode]
    figures: dict[str, Any] = {
        "teachers": teachers,
        "mode": mode,
        "lanes": lanes,
        "robot": robot,
        "sessions_started": len(ours),
        "sessions_finished": sum(1 for s in ours if s.status == "finished"),
        "teachers_failed": len(failed),
        "first_failures": [f"teacher {i}: {' '.join(line)}" for i, line in failed[:3]],
        "wall_s": round(wall_s, 1),
        "turns": len(trips),
        "round_trip_ms_p50": percentile(trips, 0.5),
        "round_trip_ms_p99": percentile(trips, 0.99),
        "dialogd_work_ms_p50": percentile(work, 0.5),
        "dialogd_work_ms_p99": percentile(work, 0.99),
        "dialogd_commit_ms_p50": percentile(commits, 0.5),
        "dialogd_commit_ms_p99": percentile(commits, 0.99),
        "dialogd_wait_ms_p50": percentile(waited, 0.5),
        "dialogd_wait_ms_p99": percentile(waited, 0.99),
        "trivial_ms_p50_idle": percentile(idle, 0.5),
        "trivial_ms_p50_loaded": percentile(sampler.trivial_ms, 0.5),
        "trivial_ms_p99_loaded": percentile(sampler.trivial_ms, 0.99),
        "trivial_unanswered": sampler.trivial_lost,
        "dialogd_rss_mib_peak": max(sampler.rss, default=None),
        "established_sockets_peak": max(sampler.sockets, default=None),
    }
    if as_json:
        print(json.dumps(figures, indent=2))
    else:
        for key, value in figures.items():
            print(f"{key:>28}  {value}")
    return 0 if figures["sessions_finished"] == teachers else 1
