"""`showme bench web`: the time from a click on an answer to the next question drawn on the
page, measured in the browser.

Real processes on loopback (dialogd, robotd, `showme web`) and Debian's headless Chromium
under Playwright; the page is taught by clicking the oracle's answers (`web_page.py`). The
page stamps `performance.now()` at the click and again in the animation frame that draws
the next question, so the figure covers the WebSocket, the web server, Zenoh, dialogd's
commit and decision, the robot's work and the page's drawing. After a demonstration, that
work includes the teacher's hand setting the board up on the robot and the camera reading
it back, so those turns are reported apart as well.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
import urllib.request
from typing import Any

from showme.clients.bench.web_page import PageTeacher, browser, start_session
from showme.stack import free_port, running_stack, showme_cmd

WAIT_S = 120.0


def _p99(values: list[float]) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, round(0.99 * (len(ordered) - 1)))]


def _wait_http(url: str) -> None:
    deadline = time.monotonic() + WAIT_S
    while time.monotonic() < deadline:
        try:
            with urllib.request.urlopen(url, timeout=1):
                return
        except OSError:
            time.sleep(0.2)
    raise SystemExit(f"showme bench web: the web server did not come up at {url}")


def _summary(values: list[float]) -> dict[str, Any]:
    if not values:
        return {"median": None, "p99": None, "n": 0}
    return {
        "median": round(statistics.median(values), 2),
        "p99": round(_p99(values), 2),
        "n": len(values),
    }


def bench_web(as_json: bool, sessions: int, symbolic: bool, policy: str) -> int:
    robotd_args = ["--symbolic"] if symbolic else []
    with running_stack(dialogd_args=["--db", "memory:"], robotd_args=robotd_args) as stack:
        port = free_port()
        stack.spawn(showme_cmd("web", "--connect", stack.endpoint, "--http", f"127.0.0.1:{port}"))
        url = f"http://127.0.0.1:{port}/"
        _wait_http(url)
        with browser() as chromium:
            page = chromium.new_page(viewport={"width": 1400, "height": 950})
            page.goto(url)
            page.wait_for_selector("#alive-robotd.up", timeout=WAIT_S * 1e3)
            for index in range(sessions + 1):  # the first one warms up, and is not counted
                if index == 1:
                    page.evaluate("window.showme.timings = []; window.showme.samples = []")
                start_session(page, f"bench-{index}", "connect4", policy)
                PageTeacher(page, "connect4", seed=index).teach()
            samples = page.evaluate("window.showme.samples")
    every = [float(s["ms"]) for s in samples]
    demo = [float(s["ms"]) for s in samples if s["after"] == "demonstration"]
    other = [float(s["ms"]) for s in samples if s["after"] != "demonstration"]
    received = [float(s["received"]) for s in samples]
    figures = {
        "message_received_ms": _summary(received),
        "click_to_question_ms": _summary(every),
        "after_other_answers_ms": _summary(other),
        "after_demonstration_ms": _summary(demo),
        "samples": [[round(float(s["ms"]), 1), s["after"]] for s in samples],
        "sessions": sessions,
        "policy": policy,
        "robot": "symbolic" if symbolic else "PyBullet Baxter + camera",
    }
    if as_json:
        print(json.dumps(figures, indent=2))
    else:
        for key, value in figures.items():
            print(f"{key:>24}  {value}")
    return 0


def cmd_bench_web(args: argparse.Namespace) -> int:
    from showme.clients.bench.web_page import BrowserMissing

    try:
        return bench_web(args.json, args.sessions, args.symbolic, args.policy)
    except BrowserMissing as error:
        raise SystemExit(f"showme bench web: {error}") from error


def register(benches: argparse._SubParsersAction) -> None:  # type: ignore[type-arg]
    web = benches.add_parser("web", help="click on an answer to the next question, in Chromium")
    web.add_argument("--json", action="store_true", help="print one JSON object")
    web.add_argument("--sessions", type=int, default=6, help="Connect Four sessions to teach")
    web.add_argument("--policy", default="best", help="the robot's policy (default best)")
    web.add_argument("--symbolic", action="store_true", help="robotd without the simulation")
    web.set_defaults(run=cmd_bench_web)
