"""`showme bench turn`: how long one turn takes across the processes.

A turn round trip is measured at the teacher: from sending an answer to receiving the next
question, which covers the answer's trip to dialogd, the commit, deciding the next question
(and, for a visual one, robotd rendering it) and the question's trip back.

Beside the turns, in chunks between the sessions, the bench measures the floor of a
durable turn on this machine (`floor.py`): a bare Zenoh round trip between two processes
with the turn's payloads plus a plain `sqlite3` commit of its rows at the store's
durability. `turn_over_floor` is the turns without robot work (median, p99) over that
floor, and `steps_share_of_turn` what share of the median turn each of dialogd's steps
takes (`outside_dialogd`: the messaging both ways and the Python around it). With
`--demo`, `demo_s` is the wall time of `showme demo` as a user runs it, daemons' start-up
and Baxter's load included.
"""

from __future__ import annotations

import json
import statistics
import subprocess
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

from rich.console import Console
from rich.progress import Progress

from showme.bus import Bus, wait_alive, zenoh_config
from showme.clients.bench.floor import Floor
from showme.clients.simulated.teacher import SimulatedTeacher
from showme.clients.teachers.link import TeacherLink
from showme.schema.game import CONNECT4
from showme.schema.wire import Observe, Observed, StartSession
from showme.stack import running_stack, showme_cmd


def _round_trips(
    bus: Bus,
    policy: str,
    sessions: int,
    visual: bool,
    between: Callable[[], None],
    first: int = 0,
) -> list[tuple[float, bool, bool]]:
    samples: list[tuple[float, bool, bool]] = []
    for index in range(first, first + sessions):
        link = TeacherLink(bus, SimulatedTeacher(CONNECT4, seed=index, noise=0.0))
        link.open(_start(policy, index), None, None)
        outcome = link.run()
        samples += [trip for trip in outcome.round_trips if trip[1] == visual]
        between()
    return samples


def _start(policy: str, index: int) -> StartSession:
    return StartSession(
        learner=f"bench-{policy}-{index}", game="connect4", policy=policy, seed=index
    )


def _p99(values: list[float]) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, round(0.99 * (len(ordered) - 1)))]


STEPS = ("receive_ms", "observe_ms", "decide_ms", "commit_ms", "next_question_ms", "publish_ms")


def _breakdown(profile: Path) -> dict[str, float]:
    """Median of each step of dialogd's plain turns (no robot work), from its profile."""
    steps = [s for s in json.loads(profile.read_text()) if not s.get("robot")]
    return {
        step: round(statistics.median(s.get(step, 0.0) for s in steps), 3)
        for step in STEPS
        if steps
    }


def bench_turn(
    as_json: bool,
    sessions: int,
    symbolic: bool,
    policy: str = "best",
    visual_sessions: int = 3,
    demo: bool = False,
) -> int:
    robotd_args = ["--symbolic"] if symbolic else []
    scratch = tempfile.TemporaryDirectory(prefix="bench-turn-")
    profile = Path(scratch.name) / "turns.json"
    dialogd_args = ["--db", "memory:", "--turn-profile", str(profile)]
    steps = 3 + sessions + visual_sessions + int(demo)  # daemons, floor, warm-up, sessions
    with Progress(console=Console(stderr=True), transient=True) as progress:
        task = progress.add_task("starting dialogd and robotd", total=steps)

        def advance(what: str | None = None) -> None:
            progress.update(task, advance=1, description=what)

        with running_stack(dialogd_args=dialogd_args, robotd_args=robotd_args) as stack:
            bus = Bus.open(zenoh_config(connect=[stack.endpoint]))
            try:
                if not (
                    wait_alive(bus, bus.keys.alive("dialogd"), 60)
                    and wait_alive(bus, bus.keys.alive("robotd"), 120)
                ):
                    raise SystemExit("showme bench: the daemons did not come up")
                robot = bus.expect(bus.keys.robot("observe"), Observe(), Observed).source
                advance("the floor: a bare Zenoh round trip, a plain sqlite3 commit")
                with Floor(_start(policy, 1)) as floor:
                    floor.chunk()
                    advance("a first session (warming up)")
                    _round_trips(bus, policy, 1, False, floor.chunk, first=sessions + 1)
                    advance(f"{sessions} sessions of {policy}, the floor between them")

                    def between() -> None:
                        floor.chunk()
                        advance()

                    plain = _round_trips(bus, policy, sessions, False, between)
                    below = floor.figures()
                progress.update(task, description=f"{visual_sessions} visual sessions")
                visual = _round_trips(bus, "visual", visual_sessions, True, advance)
                robotd_mib = _peak_mib(stack.procs[-1].pid)
            finally:
                bus.close()
        breakdown = _breakdown(profile) if profile.exists() else {}
        scratch.cleanup()
        demo_s = None
        if demo:
            progress.update(task, description="showme demo, as a user runs it")
            started = time.perf_counter()
            command = showme_cmd("demo", "--json", *(["--symbolic"] if symbolic else []))
            subprocess.run(command, check=True, stdout=subprocess.DEVNULL)
            demo_s = round(time.perf_counter() - started, 3)
            advance()
    every = [ms for ms, _, _ in plain]
    no_robot = [ms for ms, _, worked in plain if not worked]
    median_no_robot = statistics.median(no_robot) if no_robot else None
    floor_ms = below["floor_ms"]
    figures = {
        "policy": policy,
        "turn_ms_median": round(statistics.median(every), 3),
        "turn_ms_p99": round(_p99(every), 3),
        "turn_ms_median_no_robot": round(median_no_robot, 3) if median_no_robot else None,
        "turn_ms_p99_no_robot": round(_p99(no_robot), 3) if no_robot else None,
        "turns": len(every),
        "turns_no_robot": len(no_robot),
        **below,
        "turn_over_floor": {
            "median": round(median_no_robot / floor_ms, 2) if median_no_robot else None,
            "p99": round(_p99(no_robot) / floor_ms, 2) if no_robot else None,
        },
        "steps_ms_median_no_robot": breakdown,
        "steps_share_of_turn": _shares(breakdown, median_no_robot),
        "visual_turn_ms_median": (
            round(statistics.median(ms for ms, _, _ in visual), 3) if visual else None
        ),
        "visual_turns": len(visual),
        "robotd_rss_mib_peak": robotd_mib,
        "demo_s": demo_s,
        "robot": robot,
    }
    if as_json:
        print(json.dumps(figures, indent=2))
    else:
        for key, value in figures.items():
            print(f"{key:>26}  {value}")
    return 0


def _shares(breakdown: dict[str, float], turn_ms: float | None) -> dict[str, float]:
    """Each step's share of the median turn without the robot; `outside_dialogd` is the
    rest (Zenoh both ways, the teacher's side, and the Python around them)."""
    if not breakdown or not turn_ms:
        return {}
    shares = {step.removesuffix("_ms"): round(ms / turn_ms, 3) for step, ms in breakdown.items()}
    shares["outside_dialogd"] = round(1 - sum(breakdown.values()) / turn_ms, 3)
    return shares


def _peak_mib(pid: int) -> float | None:
    """A process's peak resident memory (VmHWM), in MiB."""
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmHWM:"):
                return round(int(line.split()[1]) / 1024, 1)
    except OSError:
        return None
    return None
