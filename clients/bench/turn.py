"""`showme bench turn`: how long one turn takes across the processes.

A turn round trip is measured at the teacher: from sending an answer to receiving the next
question, which covers the answer's trip to dialogd, the commit, deciding the next question
(and, for a visual one, robotd rendering it) and the question's trip back. `demo_s` is the
wall time of `showme demo` as a user runs it, daemons' start-up and Baxter's load included.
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
from showme.clients.simulated.teacher import SimulatedTeacher
from showme.clients.teachers.link import TeacherLink
from showme.schema.game import CONNECT4
from showme.schema.wire import Observe, Observed, StartSession
from showme.stack import running_stack, showme_cmd


def _round_trips(
    bus: Bus, policy: str, sessions: int, visual: bool, advance: Callable[[], None]
) -> list[tuple[float, bool, bool]]:
    samples: list[tuple[float, bool, bool]] = []
    for index in range(sessions):
        start = StartSession(
            learner=f"bench-{policy}-{index}", game="connect4", policy=policy, seed=index
        )
        link = TeacherLink(bus, SimulatedTeacher(CONNECT4, seed=index, noise=0.0))
        link.open(start, None, None)
        outcome = link.run()
        samples += [trip for trip in outcome.round_trips if trip[1] == visual]
        advance()
    return samples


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


def bench_turn(as_json: bool, sessions: int, symbolic: bool, policy: str = "best") -> int:
    robotd_args = ["--symbolic"] if symbolic else []
    scratch = tempfile.TemporaryDirectory(prefix="bench-turn-")
    profile = Path(scratch.name) / "turns.json"
    dialogd_args = ["--db", "memory:", "--turn-profile", str(profile)]
    visual_sessions = max(1, sessions // 2)
    steps = 2 + 1 + sessions + visual_sessions + 1  # daemons, warm-up, sessions, the demo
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
                advance("a first session (warming up)")
                _round_trips(bus, policy, 1, False, advance)  # first connections, imports
                advance(f"{sessions} sessions of {policy}")
                plain = _round_trips(bus, policy, sessions, False, advance)
                progress.update(task, description=f"{visual_sessions} visual sessions")
                visual = _round_trips(bus, "visual", visual_sessions, True, advance)
            finally:
                bus.close()
        breakdown = _breakdown(profile) if profile.exists() else {}
        scratch.cleanup()
        progress.update(task, description="showme demo, as a user runs it")
        started = time.perf_counter()
        demo = showme_cmd("demo", "--json", *(["--symbolic"] if symbolic else []))
        subprocess.run(demo, check=True, stdout=subprocess.DEVNULL)
        advance()
    every = [ms for ms, _, _ in plain]
    no_robot = [ms for ms, _, worked in plain if not worked]
    figures = {
        "policy": policy,
        "turn_ms_median": round(statistics.median(every), 3),
        "turn_ms_p99": round(_p99(every), 3),
        "turn_ms_p99_no_robot": round(_p99(no_robot), 3) if no_robot else None,
        "turns": len(every),
        "turns_no_robot": len(no_robot),
        "steps_ms_median_no_robot": breakdown,
        "visual_turn_ms_median": (
            round(statistics.median(ms for ms, _, _ in visual), 3) if visual else None
        ),
        "visual_turns": len(visual),
        "demo_s": round(time.perf_counter() - started, 3),
        "robot": robot,
    }
    if as_json:
        print(json.dumps(figures, indent=2))
    else:
        for key, value in figures.items():
            print(f"{key:>26}  {value}")
    return 0
