"""`showme bench study`: N simulated participants through one `showme study serve`, and the
table of tries that must be refused.

The load: dialogd (no robot, a SQLite file) and `showme study serve` as processes, a
study of N participants teaching Connect Four under the policy `best`, and N WebSocket
clients in this process, each with its own link, pressing Begin and answering every
question the oracle's way (`SimulatedTeacher`) after a pause of `--think-ms` (50: a
person's pace, compressed); beside them, `--browsers` real Chromium contexts teach through
the page as a person clicks (`clients/bench/web_page.py`). Measured: participants finished
of started, click-to-question (the answer sent to the next question received) p50 and p99,
the server's peak RSS, events lost (an answer accepted that the store does not hold),
messages of another participant's session that reached a client (crossings), and each
learner's knowledge by the true rules at the end.

The access table: after the load, each try below is made once and the store's event count
read before and after it; every one must be refused and write nothing.
"""

from __future__ import annotations

import asyncio
import csv
import http.client
import json
import os
import socket
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import partial
from pathlib import Path
from typing import Any

from showme.clients.bench.load import percentile, trivial_round_trip
from showme.clients.evaluation.measure import knowledge_report
from showme.clients.simulated.teacher import SimulatedTeacher
from showme.clients.web.tokens import Grant, sign_token
from showme.schema.game import CONNECT4
from showme.schema.wire import AskQuestion
from showme.service.knowledge.learner import replay
from showme.service.store import open_store
from showme.stack import free_port, running_stack, showme_cmd

STUDY = """name = "load"
participants = {participants}
games = ["connect4"]

[assignment]
method = "counterbalanced"

[[conditions]]
name = "best"
policy = "best"
instructions = "Teach the robot how to win Connect Four."
"""
TIMEOUT_S = 900.0
RECONNECTS = 5


@dataclass
class Participant:
    pid: str
    link: str
    session: str | None = None
    started: bool = False
    finished: bool = False
    accepted: int = 0
    click_ms: list[float] = field(default_factory=list)
    crossings: int = 0
    reconnects: int = 0
    error: str | None = None


def _socket_url(link: str) -> str:
    return link.replace("http://", "ws://").replace("/?token=", "/ws?token=")


async def _teach(person: Participant, think_s: float, seed: int) -> None:
    """One participant: Begin, then every question answered after `think_s`. A socket that
    drops is opened again and Begin pressed again, as the page does: it goes on with the
    same session (a tab closed and opened again)."""
    from websockets.exceptions import ConnectionClosed

    oracle = SimulatedTeacher(CONNECT4, seed=seed)
    answered: set[str] = set()
    for _attempt in range(RECONNECTS + 1):
        try:
            await _one_socket(person, think_s, oracle, answered)
            return
        except (ConnectionClosed, OSError, TimeoutError) as error:
            person.reconnects += 1
            person.error = f"{type(error).__name__}: {error}"
            await asyncio.sleep(1.0)
    raise RuntimeError(f"the socket dropped {RECONNECTS + 1} times")


async def _one_socket(
    person: Participant, think_s: float, oracle: SimulatedTeacher, answered: set[str]
) -> None:
    from websockets.asyncio.client import connect

    learner = f"load-{person.pid}-1"
    sent_at: float | None = None
    async with connect(
        _socket_url(person.link), max_size=2**24, open_timeout=60, ping_interval=None
    ) as ws:
        await ws.send(json.dumps({"op": "begin"}))
        async for raw in ws:
            message = json.loads(raw)
            kind = message.get("kind")
            if kind in ("started", "watching"):
                if person.session not in (None, message["session"]):
                    person.crossings += 1  # Begin again must go on with the same session
                person.started, person.session = True, message["session"]
            elif kind == "refused":
                raise RuntimeError(message.get("message"))
            elif kind == "accepted" and not message.get("duplicate"):
                person.accepted += 1
            elif kind == "question":
                ask = AskQuestion.model_validate(message["ask"])
                if ask.learner != learner or (person.session and ask.session_id != person.session):
                    person.crossings += 1
                    continue
                if ask.correlation_id in answered:
                    continue
                if sent_at is not None:
                    person.click_ms.append((time.perf_counter() - sent_at) * 1000)
                answered.add(ask.correlation_id)
                await asyncio.sleep(think_s)
                act = oracle.reply(ask.question).model_dump(mode="json")
                sent_at = time.perf_counter()
                command = {"op": "answer", "session": ask.session_id,
                           "correlation_id": ask.correlation_id, "answer": act}  # fmt: skip
                await ws.send(json.dumps(command))
            elif kind == "status" and message.get("session_id") == person.session:
                if message.get("status") == "finished":
                    person.finished = True
                    person.error = None
                    return
            elif kind == "session" and message["info"]["learner"] != learner:
                person.crossings += 1


async def _everyone(people: list[Participant], think_s: float) -> None:
    async def one(index: int, person: Participant) -> None:
        try:
            await _teach(person, think_s, seed=index)
        except Exception as error:  # one participant's failure is counted, not fatal
            person.error = f"{type(error).__name__}: {error}"

    await asyncio.wait_for(
        asyncio.gather(*(one(i, p) for i, p in enumerate(people))), timeout=TIMEOUT_S
    )


def _browsers(people: list[Participant], out: dict[str, Any]) -> None:
    """The page in real Chromium contexts, one per participant, teaching as a person clicks."""
    from showme.clients.bench.web_page import BrowserMissing, PageTeacher, browser

    try:
        with browser() as chromium:
            for index, person in enumerate(people):  # one after another: one driver thread
                context = chromium.new_context(viewport={"width": 1280, "height": 800})
                page = context.new_page()
                page.set_default_timeout(120_000)
                page.goto(person.link)
                page.wait_for_selector("#alive-dialogd.up")
                page.click("[data-testid=study-begin]")
                person.started = True
                PageTeacher(page, "connect4", seed=1000 + index).teach()
                person.finished = page.get_attribute("#session-status", "data-status") == "finished"
                person.session = page.evaluate("location.hash").removeprefix("#session=")
                person.click_ms = [float(t) for t in page.evaluate("window.showme.timings")]
                context.close()
    except BrowserMissing as error:
        out["browser_missing"] = str(error)


class Baseline:
    """dialogd's answer to a command it does no work for, straight from this process (not
    through the web server), before and during the load: the queue in dialogd itself, the
    baseline of the same run for the click-to-question times."""

    def __init__(self, endpoint: str) -> None:
        from showme.bus import Bus, zenoh_config

        self.bus = Bus.open(zenoh_config(connect=[endpoint]))
        self.loaded: list[float] = []
        self.done = threading.Event()
        self.thread = threading.Thread(target=self._run, daemon=True)

    def sample(self, times: int) -> list[float]:
        found = [trivial_round_trip(self.bus) for _ in range(times)]
        return [ms for ms in found if ms is not None]

    def start(self) -> None:
        self.thread.start()

    def _run(self) -> None:
        while not self.done.wait(0.5):
            self.loaded.extend(self.sample(1))

    def stop(self) -> None:
        self.done.set()
        self.thread.join()
        self.bus.close()


def _cpu_s(pid: int) -> float:
    """CPU seconds (user and system) a process has used so far."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return round((int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK"), 1)


def _rss_peak_mib(pid: int) -> float:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmHWM:"):
            return round(int(line.split()[1]) / 1024, 1)
    return float("nan")


def _wait_up(port: int, links: Path, proc: subprocess.Popen[bytes], timeout: float = 120.0) -> None:
    """Until the page listens and its links are written (serve writes them just after)."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            raise SystemExit(f"showme bench study: study serve ended ({proc.returncode})")
        try:
            with socket.create_connection(("127.0.0.1", port), timeout=1):
                if links.exists():
                    return
        except OSError:
            pass
        time.sleep(0.2)
    raise SystemExit("showme bench study: study serve did not come up")


def bench_study(participants: int, think_ms: float, browsers: int, as_json: bool) -> int:
    with tempfile.TemporaryDirectory(prefix="showme-bench-study-") as folder:
        return _run(Path(folder), participants, think_ms, browsers, as_json)


def _run(folder: Path, count: int, think_ms: float, browsers: int, as_json: bool) -> int:
    study, links, db = folder / "study.toml", folder / "links.csv", folder / "load.db"
    study.write_text(STUDY.format(participants=count + browsers))
    url = f"sqlite:///{db}"
    port = free_port()
    with running_stack(robot=False, dialogd_args=["--db", url]) as stack:
        where = ["--connect", stack.endpoint, "--db", str(db), "--http", f"127.0.0.1:{port}"]
        command = showme_cmd("study", "serve", str(study), *where, "--links", str(links))
        quiet = subprocess.DEVNULL
        serve = subprocess.Popen(command, stdin=quiet, stdout=quiet, stderr=quiet)
        stack.procs.append(serve)
        _wait_up(port, links, serve)
        baseline = Baseline(stack.endpoint)
        rows = list(csv.DictReader(links.open()))
        people = [Participant(r["participant"], r["link"]) for r in rows[:-1]]
        sockets, pages = people[:count], people[count : count + browsers]
        browser_out: dict[str, Any] = {}
        driver = threading.Thread(target=_browsers, args=(pages, browser_out), daemon=True)
        idle = baseline.sample(10)
        baseline.start()
        began = time.perf_counter()
        if pages:
            driver.start()
        asyncio.run(_everyone(sockets, think_ms / 1000))
        socket_wall = time.perf_counter() - began
        if pages:
            driver.join(TIMEOUT_S)
        baseline.stop()
        server_rss = _rss_peak_mib(serve.pid)
        dialogd_rss = _rss_peak_mib(stack.procs[0].pid)
        cpu = {"server_cpu_s": _cpu_s(serve.pid), "dialogd_cpu_s": _cpu_s(stack.procs[0].pid),
               "clients_cpu_s": round(time.process_time(), 1)}  # fmt: skip
        access = access_table(folder, db, port, people[0], people[1])
        stack.stop(serve)
    result = _figures(db, sockets, pages, socket_wall, server_rss, dialogd_rss, think_ms)
    result.update(cpu)
    result["dialogd_trivial_ms_p50_idle"] = percentile(idle, 0.5)
    result["dialogd_trivial_ms_p50_loaded"] = percentile(baseline.loaded, 0.5)
    result["dialogd_trivial_ms_p99_loaded"] = percentile(baseline.loaded, 0.99)
    result.update(browser_out)
    result["access"] = access
    _print(result, as_json)
    good = (
        result["finished"] == result["started"] == count + len(pages) and not result["events_lost"]
    )
    refused = all(row["refused"] and row["events_written"] == 0 for row in access)
    return 0 if good and refused and not result["crossings"] else 1


def _figures(
    db: Path,
    sockets: list[Participant],
    pages: list[Participant],
    wall_s: float,
    server_rss: float,
    dialogd_rss: float,
    think_ms: float,
) -> dict[str, Any]:
    store = open_store(f"sqlite:///{db}")
    lost = 0
    full = 0
    foreign = 0
    for person in [*sockets, *pages]:
        if person.session is None:
            continue
        events = [r.event for r in store.session_events(person.session)]
        exchanged = sum(e.type == "TurnExchanged" for e in events)
        if person in sockets:
            lost += max(0, person.accepted - exchanged)
        started = next((e for e in events if e.type == "SessionStarted"), None)
        if started is None or started.params.get("participant") != person.pid:
            foreign += 1
        learner = f"load-{person.pid}-1"
        if knowledge_report(replay([r.event for r in store.read(learner)]))["full_knowledge"]:
            full += 1
    store.close()
    clicks = [ms for p in sockets for ms in p.click_ms]
    page_clicks = [ms for p in pages for ms in p.click_ms]
    everyone = [*sockets, *pages]
    return {
        "participants": len(everyone),
        "socket_participants": len(sockets),
        "browser_participants": len(pages),
        "think_ms": think_ms,
        "started": sum(p.started for p in everyone),
        "finished": sum(p.finished for p in everyone),
        "full_knowledge": full,
        "click_to_question_ms_p50": percentile(clicks, 0.5),
        "click_to_question_ms_p99": percentile(clicks, 0.99),
        "browser_click_to_question_ms_p50": percentile(page_clicks, 0.5),
        "browser_click_to_question_ms_p99": percentile(page_clicks, 0.99),
        "answers_accepted": sum(p.accepted for p in sockets),
        "socket_wall_s": round(wall_s, 1),
        "server_rss_mib_peak": server_rss,
        "dialogd_rss_mib_peak": dialogd_rss,
        "events_lost": lost,
        "crossings": sum(p.crossings for p in everyone) + foreign,
        "reconnects": sum(p.reconnects for p in everyone),
        "errors": [f"{p.pid}: {p.error}" for p in everyone if p.error and not p.finished][:5],
    }


# --- the access table -----------------------------------------------------------------


def _count(db: Path) -> int:
    store = open_store(f"sqlite:///{db}")
    try:
        return len(store.read_all())
    finally:
        store.close()


def _socket_try(link: str, command: dict[str, Any] | None, **options: Any) -> str:
    """What the server answers a socket opened with `link` (and `command` sent on it)."""
    from websockets.exceptions import InvalidStatus
    from websockets.sync.client import connect

    try:
        with connect(_socket_url(link), open_timeout=10, **options) as ws:
            if command is None:
                return "opened"
            ws.send(json.dumps(command))
            while True:
                message = json.loads(ws.recv(timeout=30))
                if message["kind"] in ("refused", "watching", "started", "accepted", "game"):
                    return str(message["kind"]) + (
                        f": {message['message']}" if message["kind"] == "refused" else ""
                    )
    except InvalidStatus as error:
        body = error.response.body.decode(errors="replace").strip()
        return f"{error.response.status_code}: {body}"


def _http_try(port: int, path: str, host: str | None = None, origin: str | None = None) -> str:
    headers = {"Host": host} if host else {}
    if origin:
        headers["Origin"] = origin
    connection = http.client.HTTPConnection("127.0.0.1", port, timeout=10)
    connection.request("GET", path, headers=headers)
    reply = connection.getresponse()
    body = reply.read().decode(errors="replace").strip()
    connection.close()
    return f"{reply.status}: {body[:120]}" if reply.status != 200 else "200"


def access_table(
    folder: Path, db: Path, port: int, first: Participant, second: Participant
) -> list[dict[str, Any]]:
    """Each try once, with the store's events counted before and after it."""
    secret = (folder / "load.study-secret").read_bytes()
    base = f"http://127.0.0.1:{port}"
    expired = sign_token(secret, Grant("load", "participant", second.pid, int(time.time()) - 60))
    other_secret = sign_token(b"x" * 32, Grant("load", "participant", second.pid, 2**40))
    payload, _, signature = second.link.split("token=")[1].partition(".")
    tampered = f"{payload[:-2]}{'A' if payload[-2] != 'A' else 'B'}{payload[-1]}.{signature}"
    experimenter = sign_token(secret, Grant("load", "experimenter", None, 2**40))
    session = first.session or ""
    theirs = f"load-{first.pid}-1"

    def on_socket(command: dict[str, Any]) -> Callable[[], str]:
        return partial(_socket_try, second.link, command)

    def with_token(token: str) -> Callable[[], str]:
        return partial(_socket_try, f"{base}/?token={token}", None)

    answer = {"op": "answer", "session": session, "correlation_id": f"{session}.1",
              "answer": {"type": "Affirm"}}  # fmt: skip
    progress = "/study/progress.json?" + second.link.split("?")[1]
    tries: list[tuple[str, Callable[[], str]]] = [
        ("participant watches another's session", on_socket({"op": "watch", "session": session})),
        ("participant answers another's session", on_socket(answer)),
        ("participant pauses another's session", on_socket({"op": "pause", "session": session})),
        ("participant starts another's learner", on_socket({"op": "start", "learner": theirs})),
        ("participant plays another's learner", on_socket({"op": "play", "learner": theirs})),
        ("page on another origin (socket)",
         partial(_socket_try, second.link, None, origin="http://evil.example.com")),
        ("page on another origin (HTTP)",
         partial(_http_try, port, "/", origin="http://evil.example.com")),
        ("forged Host (DNS rebinding)",
         partial(_http_try, port, "/", host=f"evil.example.com:{port}")),
        ("token signed with another secret", with_token(other_secret)),
        ("token changed after signing", with_token(tampered)),
        ("expired token (socket)", with_token(expired)),
        ("expired token (page)", partial(_http_try, port, f"/?token={expired}")),
        ("no token", with_token("")),
        ("experimenter's token on a session socket", with_token(experimenter)),
        ("participant's token on the progress page", partial(_http_try, port, progress)),
    ]  # fmt: skip
    table = []
    for name, attempt in tries:
        before = _count(db)
        outcome = attempt()
        written = _count(db) - before
        refused = outcome.startswith(("403", "refused"))
        table.append({"try": name, "outcome": outcome[:160], "refused": refused,
                      "events_written": written})  # fmt: skip
    return table


def _print(result: dict[str, Any], as_json: bool) -> None:
    if as_json:
        print(json.dumps(result, indent=2))
        return
    from rich.console import Console
    from rich.table import Table

    console = Console(width=max(120, Console().width))
    figures = Table(title="showme bench study: participants through one study serve")
    figures.add_column("figure")
    figures.add_column("value", justify="right")
    for key, value in result.items():
        if key not in ("access", "errors"):
            figures.add_row(key, "-" if value is None else str(value))
    console.print(figures)
    access = Table(title="access: every try refused, nothing written")
    for column in ("try", "refused", "events written", "outcome"):
        access.add_column(column)
    for row in result["access"]:
        access.add_row(row["try"], str(row["refused"]), str(row["events_written"]),
                       row["outcome"])  # fmt: skip
    console.print(access)
    for error in result["errors"]:
        print(f"error: {error}", file=sys.stderr)
