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
import time

from showme.bus import Bus, wait_alive, zenoh_config
from showme.clients.cli.stack import running_stack, showme_cmd
from showme.clients.simulated.teacher import SimulatedTeacher
from showme.clients.teachers.link import TeacherLink, open_session
from showme.schema.game import CONNECT4
from showme.schema.wire import Observe, Observed, StartSession


def _round_trips(bus: Bus, policy: str, sessions: int, visual: bool) -> list[float]:
    samples: list[float] = []
    for index in range(sessions):
        start = StartSession(
            learner=f"bench-{policy}-{index}", game="connect4", policy=policy, seed=index
        )
        info = open_session(bus, start, None, None)
        link = TeacherLink(bus, SimulatedTeacher(CONNECT4, seed=index, noise=0.0), info)
        link.attach()
        outcome = link.run()
        samples += [ms for ms, has_image in outcome.round_trips if has_image == visual]
    return samples


def _p99(values: list[float]) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, round(0.99 * (len(ordered) - 1)))]


def bench_turn(as_json: bool, sessions: int, symbolic: bool) -> int:
    robotd_args = ["--symbolic"] if symbolic else []
    with running_stack(dialogd_args=["--db", "memory:"], robotd_args=robotd_args) as stack:
        bus = Bus.open(zenoh_config(connect=[stack.endpoint]))
        try:
            if not (
                wait_alive(bus, bus.keys.alive("dialogd"), 60)
                and wait_alive(bus, bus.keys.alive("robotd"), 120)
            ):
                raise SystemExit("showme bench: the daemons did not come up")
            robot = bus.expect(bus.keys.robot("observe"), Observe(), Observed).source
            _round_trips(bus, "best", 1, False)  # warm up: first connections, imports
            plain = _round_trips(bus, "best", sessions, False)
            visual = _round_trips(bus, "visual", max(1, sessions // 2), True)
        finally:
            bus.close()
    started = time.perf_counter()
    demo = showme_cmd("demo", "--json", *(["--symbolic"] if symbolic else []))
    subprocess.run(demo, check=True, stdout=subprocess.DEVNULL)
    figures = {
        "turn_ms_median": round(statistics.median(plain), 3),
        "turn_ms_p99": round(_p99(plain), 3),
        "turns": len(plain),
        "visual_turn_ms_median": round(statistics.median(visual), 3) if visual else None,
        "visual_turns": len(visual),
        "demo_s": round(time.perf_counter() - started, 3),
        "robot": robot,
    }
    if as_json:
        print(json.dumps(figures, indent=2))
    else:
        for key, value in figures.items():
            print(f"{key:>22}  {value}")
    return 0
